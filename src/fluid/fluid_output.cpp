// HDF5 snapshots of the fluid (eps, cell-centred u, p) with an XDMF file beside them.
#include "tumbler/fluid/fluid_solver.hpp"

#include <petscviewerhdf5.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace tumbler::fluid {

PetscErrorCode FluidSolver::write_hdf5(const std::string &dir, PetscInt index, double time)
{
  PetscFunctionBeginUser;
  char base[64];
  std::snprintf(base, sizeof base, "fluid_%05d", (int)index);
  const std::string h5 = dir + "/" + base + ".h5", xmf = dir + "/" + base + ".xmf";
  const std::string h5tmp = h5 + ".tmp", xmftmp = xmf + ".tmp";
  Vec cu;
  PetscCall(cell_velocity(&cu));
  PetscViewer v;
  PetscCall(PetscViewerHDF5Open(comm_, h5tmp.c_str(), FILE_MODE_WRITE, &v));
  PetscCall(VecView(eps_, v)); // datasets /eps, /p (nz, ny, nx) and /u (nz, ny, nx, 3), natural ordering
  PetscCall(VecView(P_, v));
  PetscCall(VecView(cu, v));
  PetscCall(PetscViewerHDF5WriteAttribute(v, "/", "time", PETSC_DOUBLE, &time));
  PetscCall(PetscViewerDestroy(&v));
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  int ok = 1;
  if (rank == 0) {
    std::ostringstream dims, dims3;
    dims << n_[2] << " " << n_[1] << " " << n_[0];
    dims3 << dims.str() << " 3";
    const std::string file = std::string(base) + ".h5";
    std::ofstream     o(xmftmp);
    o.precision(17);
    o << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"fluid\" GridType=\"Uniform\">\n";
    o << "   <Time Value=\"" << time << "\"/>\n";
    o << "   <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << n_[2] + 1 << " " << n_[1] + 1 << " " << n_[0] + 1 << "\"/>\n";
    o << "   <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n";
    o << "    <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">" << x0_[2] << " " << x0_[1] << " " << x0_[0] << "</DataItem>\n";
    o << "    <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">" << h_[2] << " " << h_[1] << " " << h_[0] << "</DataItem>\n";
    o << "   </Geometry>\n";
    const char *names[3] = {"eps", "p", "u"};
    for (int a = 0; a < 3; ++a) {
      o << "   <Attribute Name=\"" << names[a] << "\" AttributeType=\"" << (a == 2 ? "Vector" : "Scalar") << "\" Center=\"Cell\">\n";
      o << "    <DataItem Dimensions=\"" << (a == 2 ? dims3.str() : dims.str()) << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file << ":/" << names[a] << "</DataItem>\n";
      o << "   </Attribute>\n";
    }
    o << "  </Grid>\n </Domain>\n</Xdmf>\n";
    o.close();
    ok = o.good() && std::rename(h5tmp.c_str(), h5.c_str()) == 0 && std::rename(xmftmp.c_str(), xmf.c_str()) == 0;
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm_));
  PetscCheck(ok, comm_, PETSC_ERR_FILE_WRITE, "fluid snapshot: cannot write or rename %s / %s", h5.c_str(), xmf.c_str());
  PetscFunctionReturn(0);
}

} // namespace tumbler::fluid

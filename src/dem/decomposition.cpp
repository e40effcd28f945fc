#include "tumbler/dem/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace tumbler::dem {

namespace {
constexpr int    kMaxBins = 512, kMinBins = 64;
constexpr double kInf = std::numeric_limits<double>::infinity();
} // namespace

const Registry<DecompositionType> &decomposition_types()
{
  static const Registry<DecompositionType> r = [] {
    Registry<DecompositionType> reg("decomposition");
    reg.add("rcb", "recursive coordinate bisection: each cut across the longest extent of its grains, balanced by grain weight (decomposition.hpp)",
            DecompositionType::rcb);
    reg.add("slab", "every cut along x: P slabs balanced by grain weight (decomposition.hpp)", DecompositionType::slab);
    return reg;
  }();
  return r;
}

void Decomposition::reset(int size)
{
  size_  = size;
  built_ = false;
  nodes_.assign(1, Node{});
  nodes_[0].n = size;
  for (size_t k = 0; k < nodes_.size(); ++k) { // breadth first: a node's children after every node of its depth
    if (nodes_[k].n < 2) continue;
    const int r0 = nodes_[k].r0, n = nodes_[k].n, nl = n / 2, depth = nodes_[k].depth + 1;
    Node      left, right;
    left.r0 = r0, left.n = nl, left.depth = depth;
    right.r0 = r0 + nl, right.n = n - nl, right.depth = depth;
    nodes_[k].child[0] = (int)nodes_.size();
    nodes_.push_back(left);
    nodes_[k].child[1] = (int)nodes_.size();
    nodes_.push_back(right);
  }
  lo_.assign(3 * size, -kInf);
  hi_.assign(3 * size, kInf);
}

PetscErrorCode Decomposition::build(MPI_Comm comm, DecompositionType type, PetscInt n, const double *x, const PetscInt64 *w)
{
  PetscFunctionBeginUser;
  std::vector<int> node_of(n, 0); // each local grain's node, descended level by level
  // each node's box while building, clipped to the grains' bounding box (a node without
  // grains is cut in its middle: its ranks get nothing either way)
  std::vector<double> blo(3 * nodes_.size(), -kInf), bhi(3 * nodes_.size(), kInf);
  {
    double bb[6] = {kInf, kInf, kInf, kInf, kInf, kInf}; // lo, -hi
    for (PetscInt i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) {
        bb[d]     = std::min(bb[d], x[3 * i + d]);
        bb[3 + d] = std::min(bb[3 + d], -x[3 * i + d]);
      }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, bb, 6, MPI_DOUBLE, MPI_MIN, comm));
    for (int d = 0; d < 3; ++d) {
      blo[d] = bb[d] == kInf ? 0.0 : bb[d];
      bhi[d] = bb[d] == kInf ? 0.0 : -bb[3 + d];
    }
  }
  PetscInt64 n_all = n;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n_all, 1, MPIU_INT64, MPI_SUM, comm));
  const int max_depth = nodes_.back().depth;
  for (int depth = 0; depth < max_depth; ++depth) {
    std::vector<int> level; // internal nodes of this depth
    std::vector<int> slot(nodes_.size(), -1);
    for (size_t k = 0; k < nodes_.size(); ++k)
      if (nodes_[k].depth == depth && nodes_[k].n > 1) {
        slot[k] = (int)level.size();
        level.push_back((int)k);
      }
    const size_t G = level.size();
    // bins per node: about 16 grains each, 64 to 512 (the deep levels of many ranks would
    // otherwise sum 512 bins for every one of their nodes: 2 MiB at 1024 ranks)
    const int bins = (int)std::min<PetscInt64>(kMaxBins, std::max<PetscInt64>(kMinBins, (n_all >> depth) / 16));
    // 1. the grains' extent per node (lo, -hi)
    std::vector<double> ext(6 * G, kInf);
    for (PetscInt i = 0; i < n; ++i) {
      const int g = slot[node_of[i]];
      if (g < 0) continue;
      for (int d = 0; d < 3; ++d) {
        ext[6 * g + d]     = std::min(ext[6 * g + d], x[3 * i + d]);
        ext[6 * g + 3 + d] = std::min(ext[6 * g + 3 + d], -x[3 * i + d]);
      }
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, ext.data(), (int)ext.size(), MPI_DOUBLE, MPI_MIN, comm));
    std::vector<int>    axis(G, 0);
    std::vector<double> elo(G), ewidth(G);
    for (size_t g = 0; g < G; ++g) {
      const bool empty = ext[6 * g] == kInf;
      double     span[3];
      for (int d = 0; d < 3; ++d) span[d] = empty ? 0.0 : -ext[6 * g + 3 + d] - ext[6 * g + d];
      if (type == DecompositionType::rcb)
        for (int d = 1; d < 3; ++d)
          if (span[d] > span[axis[g]]) axis[g] = d;
      elo[g]    = empty ? 0.0 : ext[6 * g + axis[g]];
      ewidth[g] = span[axis[g]];
    }
    // 2. weight histograms along each node's axis
    std::vector<PetscInt64> hist(G * bins, 0);
    for (PetscInt i = 0; i < n; ++i) {
      const int g = slot[node_of[i]];
      if (g < 0) continue;
      const double t = ewidth[g] > 0 ? (x[3 * i + axis[g]] - elo[g]) / ewidth[g] * bins : 0.0;
      const int    b = std::min(bins - 1, std::max(0, (int)t));
      hist[g * bins + b] += w ? w[i] : 1;
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, hist.data(), (int)hist.size(), MPIU_INT64, MPI_SUM, comm));
    // 3. the cuts: the running weight crosses the share of the lower ranks
    for (size_t g = 0; g < G; ++g) {
      Node             &nd  = nodes_[level[g]];
      const PetscInt64 *h   = hist.data() + g * bins;
      PetscInt64        tot = 0;
      for (int b = 0; b < bins; ++b) tot += h[b];
      nd.axis     = axis[g];
      const int k = level[g];
      if (tot == 0) {
        const double a = std::max(blo[3 * k + nd.axis], -1e300), c = std::min(bhi[3 * k + nd.axis], 1e300);
        nd.cut = 0.5 * (a + c);
      } else {
        const double target = (double)tot * (nd.n / 2) / nd.n;
        double       cum    = 0;
        int          b      = 0;
        while (b < bins - 1 && cum + (double)h[b] < target) cum += (double)h[b++];
        const double frac = h[b] > 0 ? std::min(1.0, std::max(0.0, (target - cum) / (double)h[b])) : 0.0;
        nd.cut            = elo[g] + (b + frac) * ewidth[g] / bins;
      }
      for (int s = 0; s < 2; ++s) {
        const int c = nd.child[s];
        for (int d = 0; d < 3; ++d) {
          blo[3 * c + d] = blo[3 * k + d];
          bhi[3 * c + d] = bhi[3 * k + d];
        }
      }
      bhi[3 * nd.child[0] + nd.axis] = std::min(bhi[3 * k + nd.axis], nd.cut);
      blo[3 * nd.child[1] + nd.axis] = std::max(blo[3 * k + nd.axis], nd.cut);
    }
    // 4. the grains descend
    for (PetscInt i = 0; i < n; ++i) {
      const Node &nd = nodes_[node_of[i]];
      if (slot[node_of[i]] >= 0) node_of[i] = nd.child[x[3 * i + nd.axis] >= nd.cut];
    }
  }
  built_ = true;
  boxes_from_cuts();
  PetscFunctionReturn(0);
}

void Decomposition::boxes_from_cuts()
{
  for (int r = 0; r < size_; ++r) {
    double *lo = &lo_[3 * r], *hi = &hi_[3 * r];
    for (int d = 0; d < 3; ++d) lo[d] = -kInf, hi[d] = kInf;
    int k = 0;
    while (nodes_[k].n > 1) {
      const Node &nd   = nodes_[k];
      const bool  high = r >= nd.r0 + nd.n / 2;
      if (high) lo[nd.axis] = std::max(lo[nd.axis], nd.cut);
      else hi[nd.axis] = std::min(hi[nd.axis], nd.cut);
      k = nd.child[high];
    }
  }
}

int Decomposition::owner(const double *x) const
{
  int k = 0;
  while (nodes_[k].n > 1) k = nodes_[k].child[x[nodes_[k].axis] >= nodes_[k].cut];
  return nodes_[k].r0;
}

void Decomposition::box(int r, double lo[3], double hi[3]) const
{
  for (int d = 0; d < 3; ++d) {
    lo[d] = lo_[3 * r + d];
    hi[d] = hi_[3 * r + d];
  }
}

double Decomposition::distance2(int r, const double *x) const
{
  double s = 0;
  for (int d = 0; d < 3; ++d) {
    const double g = std::max({0.0, lo_[3 * r + d] - x[d], x[d] - hi_[3 * r + d]});
    s += g * g;
  }
  return s;
}

std::vector<int> Decomposition::neighbours(int r, double cut) const
{
  std::vector<int> out;
  for (int q = 0; q < size_; ++q) {
    if (q == r) continue;
    double s = 0;
    for (int d = 0; d < 3; ++d) {
      const double g = std::max({0.0, lo_[3 * q + d] - hi_[3 * r + d], lo_[3 * r + d] - hi_[3 * q + d]});
      s += g * g;
    }
    if (s < cut * cut) out.push_back(q);
  }
  return out;
}

std::string Decomposition::text() const
{
  std::string s;
  char        buf[64];
  for (const Node &nd : nodes_) {
    if (nd.n < 2) continue;
    std::snprintf(buf, sizeof buf, "%s%d:%.17g", s.empty() ? "" : " ", nd.axis, nd.cut);
    s += buf;
  }
  return s;
}

bool Decomposition::parse(const std::string &s, int size)
{
  reset(size);
  const char *p = s.c_str();
  for (Node &nd : nodes_) {
    if (nd.n < 2) continue;
    char *end;
    long  a = std::strtol(p, &end, 10);
    if (end == p || *end != ':' || a < 0 || a > 2) return false;
    p              = end + 1;
    const double c = std::strtod(p, &end);
    if (end == p || !std::isfinite(c)) return false;
    p       = end;
    nd.axis = (int)a;
    nd.cut  = c;
  }
  while (*p == ' ') ++p;
  if (*p) return false;
  built_ = true;
  boxes_from_cuts();
  return true;
}

} // namespace tumbler::dem

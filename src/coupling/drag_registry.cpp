#include "tumbler/coupling/drag_beetstra.hpp"
#include "tumbler/coupling/drag_di_felice.hpp"
#include "tumbler/coupling/drag_gidaspow.hpp"
#include "tumbler/coupling/drag_gidaspow_cfdem.hpp"
#include "tumbler/coupling/drag_law.hpp"
#include "tumbler/coupling/drag_schiller_naumann.hpp"

namespace tumbler::coupling {

const Registry<DragLaw> &drag_laws()
{
  static const Registry<DragLaw> r = [] {
    Registry<DragLaw> reg("drag law");
    reg.add("gidaspow", "Ergun (eps <= 0.8) / Wen-Yu with C_D cap 0.44, K = beta V/(eps (1-eps)), the paper's law mended (drag_gidaspow.hpp)", DragLaw{drag_gidaspow, true});
    reg.add("gidaspow_cfdem", "Gidaspow as CFDEMcoupling's GidaspowDrag: no C_D cap, model B, eps clamped to [0.1, 1] (drag_gidaspow_cfdem.hpp)",
            DragLaw{drag_gidaspow_cfdem, true});
    reg.add("schiller_naumann", "lone sphere, 24/Re (1 + 0.15 Re^0.687), 0.44 above Re = 1000, no eps correction (drag_schiller_naumann.hpp)",
            DragLaw{drag_schiller_naumann, false});
    reg.add("di_felice", "Di Felice 1994, eps^(2-chi) voidage function, model A (drag_di_felice.hpp)", DragLaw{drag_di_felice, false});
    reg.add("beetstra", "Beetstra, van der Hoef & Kuipers 2007 eq. 16, model A (drag_beetstra.hpp)", DragLaw{drag_beetstra, false});
    return reg;
  }();
  return r;
}

} // namespace tumbler::coupling

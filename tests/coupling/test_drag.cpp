// Drag laws on their own (no MPI, no fields): values worked out by hand from each law's
// formula, the Stokes and lone-sphere limits, finiteness over the whole (eps, slip) range,
// the CFDEM clamp, and the -drag_type registry.
#include "test_util.hpp"
#include "tumbler/coupling/drag_beetstra.hpp"
#include "tumbler/coupling/drag_di_felice.hpp"
#include "tumbler/coupling/drag_gidaspow.hpp"
#include "tumbler/coupling/drag_gidaspow_cfdem.hpp"
#include "tumbler/coupling/drag_law.hpp"
#include "tumbler/coupling/drag_schiller_naumann.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

using namespace tumbler::coupling;

namespace {

// The paper's grain in water: d = 2 mm, rho_f = 1000 kg/m3, mu_f = 1e-3 Pa s, so that
// Re = rho_f eps d slip / mu_f = 2000 eps slip, V = pi d^3/6 = 4.188790205e-9 m3 and
// 3 pi mu_f d = 1.884955592e-5 kg/s.
constexpr double D = 2e-3, RHO = 1000.0, MU = 1e-3;
const double     STOKES = 3.0 * M_PI * MU * D;

DragInput grain(double eps, double slip)
{
  return {eps, D, slip, RHO, MU};
}
double rel(double got, double want)
{
  return std::abs(got / want - 1.0);
}

struct Law {
  const char *name;
  DragFn      fn;
};
const Law LAWS[] = {{"gidaspow", drag_gidaspow},
                    {"gidaspow_cfdem", drag_gidaspow_cfdem},
                    {"schiller_naumann", drag_schiller_naumann},
                    {"di_felice", drag_di_felice},
                    {"beetstra", drag_beetstra}};

} // namespace

TEST_CASE("gidaspow matches hand-computed values on both branches", "[unit][coupling]")
{
  // eps = 0.6, slip = 0.05: Re = 60, Ergun branch.
  // beta/(1-eps) = 150*0.4*1e-3/(0.6*4e-6) + 1.75*1000*0.05/2e-3 = 25000 + 43750 = 68750
  // K = V/eps * 68750 = 4.188790205e-9/0.6 * 68750 = 4.799655443e-4
  CHECK(rel(drag_gidaspow(grain(0.6, 0.05)), 4.799655443e-4) < 1e-9);
  // eps = 0.9, slip = 0.1: Re = 180, Wen-Yu branch.
  // Re^0.687 = 35.43008637, 1 + 0.15 Re^0.687 = 6.314512955, C_D = 24/180*6.3145 = 0.8419350607
  // eps^-2.65 = 1.322078827; K = (pi/8) 1000 4e-6 (0.8419350607*0.1) 1.322078827 = 1.748460487e-4
  CHECK(rel(drag_gidaspow(grain(0.9, 0.1)), 1.748460487e-4) < 1e-9);
  // eps = 1, slip = 0.01: Re = 20; Re^0.687 = 7.830826594, 1 + 0.15 Re^0.687 = 2.174623989
  // K = 3 pi mu d * 2.174623989 = 4.099069649e-5 (Schiller-Naumann)
  CHECK(rel(drag_gidaspow(grain(1.0, 0.01)), 4.099069649e-5) < 1e-9);
  // eps = 0.95, slip = 1: Re = 1900 > 1000, C_D = 0.44; eps^-2.65 = 1.145598526
  // K = (pi/8) 1000 4e-6 0.44*1 1.145598526 = 7.917808606e-4
  CHECK(rel(drag_gidaspow(grain(0.95, 1.0)), 7.917808606e-4) < 1e-9);
  // eps = 0.8 is still Ergun (the switch is eps > 0.8), slip = 0.05:
  // 150*0.2*1e-3/(0.8*4e-6) + 43750 = 9375 + 43750 = 53125; K = V/0.8 * 53125 = 2.781618495e-4
  CHECK(rel(drag_gidaspow(grain(0.8, 0.05)), 2.781618495e-4) < 1e-9);
}

TEST_CASE("gidaspow's K is the total force: a fixed bed gives the Ergun pressure gradient", "[unit][coupling]")
{
  // eps = 0.6, interstitial slip 0.05 m/s, superficial U = eps slip = 0.03 m/s. Ergun:
  // -dp/dx = 150 mu (1-eps)^2 U/(eps^3 d^2) + 1.75 rho (1-eps) U^2/(eps^3 d)
  //        = 150*1e-3*0.16*0.03/(0.216*4e-6) + 1.75*1000*0.4*9e-4/(0.216*2e-3) = 833.3333 + 1458.3333 = 2291.6667 Pa/m
  // n = (1-eps)/V grains per m3 of bed, each pushed by K slip: n K slip must be all of it (no
  // separate pressure-gradient force). A model-A coupling (-eps grad p in the fluid, -V grad p on the
  // grain) expects eps times this K.
  const double v = M_PI * D * D * D / 6.0, n = 0.4 / v;
  CHECK(rel(n * drag_gidaspow(grain(0.6, 0.05)) * 0.05, 2291.666666667) < 1e-9);
}

TEST_CASE("gidaspow_cfdem matches hand-computed values: no C_D cap, eps clamped", "[unit][coupling]")
{
  // eps = 0.6, slip = 0.05, Ergun with nu = 1e-6: betaP = 150*0.4*1e-6*1000/(0.6*4e-6) +
  // 1.75*0.05*1000/2e-3 = 68750, K = V betaP / 0.6 = 4.799655443e-4 (the same as gidaspow)
  CHECK(rel(drag_gidaspow_cfdem(grain(0.6, 0.05)), 4.799655443e-4) < 1e-9);
  // eps = 0.95, slip = 1: Re = 1900, no cap: Re^0.687 = 178.8560865, 1 + 0.15 Re^0.687 = 27.82841298
  // C_D = 24/1900*27.828 = 0.3515167955 (gidaspow uses 0.44 here)
  // K = V betaP/eps = (pi/8) 1000 4e-6 0.3515167955 1.145598526 = 6.325551610e-4
  CHECK(rel(drag_gidaspow_cfdem(grain(0.95, 1.0)), 6.325551610e-4) < 1e-9);
  // eps = 0.05 is clamped to 0.1, slip = 0.05: betaP = 150*0.9*1e-3/(0.1*4e-6) + 43750
  // = 337500 + 43750 = 381250; K = V/0.1 * 381250 = 1.596976266e-2
  CHECK(rel(drag_gidaspow_cfdem(grain(0.05, 0.05)), 1.596976266e-2) < 1e-9);
}

TEST_CASE("schiller_naumann matches hand-computed values and ignores eps", "[unit][coupling]")
{
  // slip = 0.01: Re = 20, K = 3 pi mu d * 2.174623989 = 4.099069649e-5
  CHECK(rel(drag_schiller_naumann(grain(1.0, 0.01)), 4.099069649e-5) < 1e-9);
  CHECK(drag_schiller_naumann(grain(0.5, 0.01)) == drag_schiller_naumann(grain(1.0, 0.01)));
  // slip = 1: Re = 2000, Newton: K = (pi/8) 0.44 1000 4e-6 1 = 6.911503838e-4
  CHECK(rel(drag_schiller_naumann(grain(1.0, 1.0)), 6.911503838e-4) < 1e-9);
  // the switch at Re = 1000 (slip = 0.5) costs 0.3 %: 24/1000 (1 + 0.15*1000^0.687) = 0.4385
  const double below = drag_schiller_naumann(grain(1.0, 0.5)), above = drag_schiller_naumann(grain(1.0, 0.5 * (1 + 1e-12)));
  CHECK(rel(below, above) < 4e-3);
}

TEST_CASE("di_felice matches hand-computed values", "[unit][coupling]")
{
  // eps = 0.6, slip = 0.05: Re = 60, sqrt(Re) = 7.745966692, C_D = (0.63 + 4.8/7.746)^2 = 1.561693443
  // log10 Re = 1.778151250, chi = 3.7 - 0.65 exp(-(1.5 - 1.778)^2/2) = 3.074664501
  // eps^(2-chi) = 0.6^-1.074664501 = 1.731462045
  // K = (pi/8) 1000 4e-6 (1.561693443*0.05) 1.731462045 = 2.123726782e-4
  CHECK(rel(drag_di_felice(grain(0.6, 0.05)), 2.123726782e-4) < 1e-9);
  // eps = 0.9, slip = 0.1: Re = 180, C_D = (0.63 + 4.8/13.41640786)^2 = 0.9756913043
  // chi = 3.7 - 0.65 exp(-(1.5 - 2.255272505)^2/2) = 3.211297420, 0.9^-1.211297420 = 1.136124513
  // K = (pi/8) 1000 4e-6 (0.9756913043*0.1) 1.136124513 = 1.741238422e-4
  CHECK(rel(drag_di_felice(grain(0.9, 0.1)), 1.741238422e-4) < 1e-9);
  // eps = 1, slip = 0.01: Re = 20, C_D = (0.63 + 4.8/4.472135955)^2 = 2.901273913, eps^(2-chi) = 1
  // K = (pi/8) 1000 4e-6 (2.901273913*0.01) = 4.557310405e-5
  CHECK(rel(drag_di_felice(grain(1.0, 0.01)), 4.557310405e-5) < 1e-9);
}

TEST_CASE("beetstra matches hand-computed values", "[unit][coupling]")
{
  // eps = 0.6 (phi = 0.4), slip = 0.05: Re = 60.
  // 10 phi/eps^2 = 11.11111111; eps^2 (1 + 1.5 sqrt(phi)) = 0.7015259873
  // Re^-0.343 = 0.2455240962; 1/eps + 3 eps phi + 8.4 Re^-0.343 = 4.449069075
  // 10^(3 phi) = 15.84893192, Re^-(1+4 phi)/2 = Re^-1.3 = 0.004879815189, denominator 1.077339859
  // inertial term 0.413*60/(24*0.36) * 4.449069075/1.077339859 = 11.84415222
  // F = 23.65678932; K = 3 pi mu d eps F = 1.884955592e-5*0.6*23.65678932 = 2.675519839e-4
  CHECK(rel(beetstra_f(0.6, 60.0), 23.65678932) < 1e-9);
  CHECK(rel(drag_beetstra(grain(0.6, 0.05)), 2.675519839e-4) < 1e-9);
  // eps = 0.9 (phi = 0.1), slip = 0.1: Re = 180.
  // 1.234567901 + 1.194216736; Re^-0.343 = 0.1684385642, numerator 2.795995050
  // 10^0.3 = 1.995262315, Re^-0.7 = 0.02638209297, denominator 1.052639196
  // inertial 0.413*180/(24*0.81) * 2.795995050/1.052639196 = 10.15741407; F = 12.58619871
  // K = 1.884955592e-5*0.9*12.58619871 = 2.135198308e-4
  CHECK(rel(drag_beetstra(grain(0.9, 0.1)), 2.135198308e-4) < 1e-9);
  // eps = 1 (phi = 0), slip = 0.01: Re = 20. Stokes part 0 + 1 = 1
  // numerator 1 + 0 + 8.4*0.3578876496 = 4.006256256, denominator 1 + 20^-0.5 = 1.223606798
  // inertial 0.413*20/24 * 4.006256256/1.223606798 = 1.126848808; F = 2.126848808
  // K = 1.884955592e-5*2.126848808 = 4.009015554e-5
  CHECK(rel(drag_beetstra(grain(1.0, 0.01)), 4.009015554e-5) < 1e-9);
}

TEST_CASE("at eps = 1 and small Re every law gives its Stokes limit", "[unit][coupling]")
{
  // Re = 2000 slip: slip = 5e-10 gives Re = 1e-6, where the Re corrections are below 1e-3
  // (Di Felice's is the largest: 2*0.63*4.8 sqrt(Re)/23.04 = 2.6e-4).
  for (const Law &law : LAWS)
    for (double slip : {0.0, 5e-10}) {
      // Di Felice's own limit: C_D -> 4.8^2/Re = 23.04/Re, i.e. 0.96 of Stokes' 24/Re
      const double want = std::string(law.name) == "di_felice" ? 0.96 * STOKES : STOKES;
      const double got  = law.fn(grain(1.0, slip));
      std::printf("%-16s eps = 1, slip = %g: K = %.10e, K/(3 pi mu d) = %.8f\n", law.name, slip, got, got / STOKES);
      CHECK(rel(got, want) < 1e-3);
    }
  // and at slip = 0 exactly these are the limits to round-off
  CHECK(rel(drag_gidaspow(grain(1.0, 0.0)), STOKES) < 1e-14);
  CHECK(rel(drag_schiller_naumann(grain(1.0, 0.0)), STOKES) < 1e-14);
  CHECK(rel(drag_beetstra(grain(1.0, 0.0)), STOKES) < 1e-14);
  CHECK(rel(drag_di_felice(grain(1.0, 0.0)), 0.96 * STOKES) < 1e-14);
}

TEST_CASE("the slip -> 0 limits inside a bed are the laws' own Stokes forms", "[unit][coupling]")
{
  // Di Felice at slip = 0: chi = 3.7, K = 0.96 (3 pi mu d) eps^-2.7; 0.6^-2.7 = 3.971147
  CHECK(rel(drag_di_felice(grain(0.6, 0.0)), 0.96 * STOKES * std::pow(0.6, -2.7)) < 1e-12);
  // and K is continuous there (the sqrt(Re) correction, 0.2625 sqrt(Re) = 2.6e-5 at Re = 1e-8)
  CHECK(rel(drag_di_felice(grain(0.6, 1e-11 / 1.2)), drag_di_felice(grain(0.6, 0.0))) < 1e-4);
  // Beetstra at Re = 0: F = 10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi)) = 11.11111111 + 0.7015259873
  CHECK(rel(drag_beetstra(grain(0.6, 0.0)), STOKES * 0.6 * (11.11111111111111 + 0.7015259872981849)) < 1e-12);
  // Gidaspow Wen-Yu at Re = 0: K = 3 pi mu d eps^-3.65
  CHECK(rel(drag_gidaspow(grain(0.9, 0.0)), STOKES * std::pow(0.9, -3.65)) < 1e-12);
}

TEST_CASE("gidaspow at eps = 1 is Schiller-Naumann, Newton regime included", "[unit][coupling]")
{
  for (double slip : {0.0, 1e-9, 1e-4, 0.01, 0.1, 0.5, 0.5000001, 1.0, 10.0}) {
    CHECK(rel(drag_gidaspow(grain(1.0, slip)), drag_schiller_naumann(grain(1.0, slip))) < 1e-12);
    // the CFDEM form too, as long as the missing cap does not matter (Re <= 1000)
    if (2000.0 * slip <= 1000.0)
      CHECK(rel(drag_gidaspow_cfdem(grain(1.0, slip)), drag_schiller_naumann(grain(1.0, slip))) < 1e-12);
  }
}

TEST_CASE("gidaspow_cfdem equals gidaspow up to Re = 1000 and clamps eps to [0.1, 1]", "[unit][coupling]")
{
  for (double eps : {0.1, 0.3, 0.6, 0.8, 0.80001, 0.9, 0.99, 1.0})
    for (double slip : {0.0, 1e-3, 0.05, 0.5})
      if (2000.0 * eps * slip <= 1000.0)
        CHECK(rel(drag_gidaspow_cfdem(grain(eps, slip)), drag_gidaspow(grain(eps, slip))) < 1e-12);
  // above Re = 1000 on the Wen-Yu branch CFDEM keeps 24/Re (1 + 0.15 Re^0.687): 0.3515 < 0.44
  CHECK(drag_gidaspow_cfdem(grain(0.95, 1.0)) < drag_gidaspow(grain(0.95, 1.0)));
  for (double slip : {0.0, 0.05, 2.0}) {
    CHECK(drag_gidaspow_cfdem(grain(0.05, slip)) == drag_gidaspow_cfdem(grain(0.1, slip)));
    CHECK(drag_gidaspow_cfdem(grain(1e-6, slip)) == drag_gidaspow_cfdem(grain(0.1, slip)));
    CHECK(drag_gidaspow_cfdem(grain(1.0 + 1e-9, slip)) == drag_gidaspow_cfdem(grain(1.0, slip)));
  }
}

TEST_CASE("every law is finite and positive over eps in (0, 1] and slip >= 0", "[unit][coupling]")
{
  for (const Law &law : LAWS)
    for (double eps : {1e-3, 0.05, 0.1, 0.3, 0.6, 0.8, 0.8 + 1e-12, 0.9, 1.0 - 1e-12, 1.0})
      for (double slip : {0.0, 1e-300, 1e-12, 1e-6, 1e-3, 0.1, 0.5, 1.0, 10.0, 100.0}) {
        const double k = law.fn(grain(eps, slip));
        INFO(law.name << " eps = " << eps << " slip = " << slip << " K = " << k);
        CHECK(std::isfinite(k));
        CHECK(k > 0.0);
      }
}

TEST_CASE("the -drag_type registry finds the five laws and lists them on a typo", "[unit][coupling]")
{
  const auto &reg = drag_laws();
  CHECK(reg.names() == "gidaspow, gidaspow_cfdem, schiller_naumann, di_felice, beetstra");
  for (const Law &law : LAWS) {
    const DragLaw *fn = nullptr;
    REQUIRE(reg.find("-drag_type", law.name, &fn) == 0);
    REQUIRE(fn);
    CHECK(fn->coefficient == law.fn);
    // the Gidaspow forms give the total force (model-B size), the others the model-A drag
    CHECK(fn->total_force == (std::string(law.name).rfind("gidaspow", 0) == 0));
  }
  std::string msg;
  {
    tumbler::test_support::ErrorCapture cap;
    const DragLaw                      *fn = nullptr;
    CHECK(reg.find("-drag_type", "stokes", &fn) != 0);
    CHECK(fn == nullptr);
    msg = cap.message();
  }
  std::printf("-drag_type stokes -> %s\n", msg.c_str());
  CHECK(msg.find("-drag_type") != std::string::npos);
  CHECK(msg.find("'stokes'") != std::string::npos);
  CHECK(msg.find(reg.names()) != std::string::npos);
  // every description names the header that writes its formula down
  for (const Law &law : LAWS)
    CHECK(reg.describe().find(std::string("drag_") + law.name + ".hpp") != std::string::npos);
}

#include "tumbler/dem/contact_table.hpp"
#include "tumbler/dem/contact_normal_hertz.hpp"

#include <map>

namespace tumbler::dem {

void species_elastic(const DemParams &p, int a, double *young, double *poisson)
{
  const MaterialOverrides &o = p.overrides;
  *young                     = o.young.empty() ? p.material.young : o.young[a];
  *poisson                   = o.poisson.empty() ? p.material.poisson : o.poisson[a];
}

void wall_elastic(const DemParams &p, int a, double *young, double *poisson)
{
  species_elastic(p, a, young, poisson);
  if (p.overrides.wall_young) *young = *p.overrides.wall_young;
  if (p.overrides.wall_poisson) *poisson = *p.overrides.wall_poisson;
}

namespace {
double pick(const std::vector<double> &v, int k, double fallback) { return v.empty() ? fallback : v.size() == 1 ? v[0] : v[k]; }
} // namespace

ContactTable contact_table(const DemParams &p)
{
  const MaterialOverrides &o = p.overrides;
  ContactTable             t;
  t.n = (int)p.species.size();
  t.grain.resize((size_t)t.n * t.n);
  t.wall.resize(t.n);
  std::map<double, double> alpha_of; // alpha(e) integrates an ODE: once per distinct e
  auto                     alpha = [&](double e) {
    auto it = alpha_of.find(e);
    if (it == alpha_of.end()) it = alpha_of.emplace(e, hertz_alpha_of_restitution(e)).first;
    return it->second;
  };
  for (int a = 0; a < t.n; ++a) {
    double ea, nua;
    species_elastic(p, a, &ea, &nua);
    for (int b = a; b < t.n; ++b) {
      double eb, nub;
      species_elastic(p, b, &eb, &nub);
      const int  k = pair_index(a, b, t.n);
      ContactLaw l{};
      l.e_star             = effective_young(ea, nua, eb, nub);
      l.g_star             = effective_shear(ea, nua, eb, nub);
      l.e                  = pick(o.restitution, k, p.material.restitution);
      l.mu_s               = pick(o.friction, k, p.material.friction);
      l.mu_r               = pick(o.rolling, k, p.material.rolling);
      l.alpha              = alpha(l.e);
      l.dt                 = p.dt;
      t.grain[a * t.n + b] = t.grain[b * t.n + a] = l;
    }
  }
  for (int a = 0; a < t.n; ++a) {
    double ea, nua, ew, nuw;
    species_elastic(p, a, &ea, &nua);
    wall_elastic(p, a, &ew, &nuw);
    const ContactLaw &self = t.of(a, a);
    ContactLaw        l    = self;
    l.e_star               = effective_young(ea, nua, ew, nuw);
    l.g_star               = effective_shear(ea, nua, ew, nuw);
    l.e                    = pick(o.wall_restitution, a, self.e);
    l.mu_s                 = pick(o.wall_friction, a, self.mu_s);
    l.mu_r                 = pick(o.wall_rolling, a, self.mu_r);
    l.alpha                = alpha(l.e);
    t.wall[a]              = l;
  }
  return t;
}

} // namespace tumbler::dem

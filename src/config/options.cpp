#include "tumbler/config/options.hpp"
#include "tumbler/config/error.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace tumbler::options {

bool Range::contains(double v) const
{
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

static std::string num(double v)
{
  if (v >= 1e299) return "inf";
  if (v <= -1e299) return "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string Range::str() const { return std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]"); }

PetscErrorCode check_range(const char *option, double value, const Range &range, const char *unit)
{
  PetscFunctionBeginUser;
  TUMBLER_CHECK_INPUT(range.contains(value), "%s = %g %s is out of range: allowed %s", option, value, unit ? unit : "", range.str().c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode check_int_range(const char *option, PetscInt value, PetscInt lo, PetscInt hi)
{
  PetscFunctionBeginUser;
  TUMBLER_CHECK_INPUT(value >= lo && value <= hi, "%s = %" PetscInt_FMT " is out of range: allowed [%" PetscInt_FMT ", %" PetscInt_FMT "]", option, value, lo,
                      hi);
  PetscFunctionReturn(0);
}

template <class T, class Conv> static PetscErrorCode parse_list(const char *option, const std::string &text, std::vector<T> *out, Conv conv)
{
  PetscFunctionBeginUser;
  out->clear();
  std::stringstream ss(text);
  std::string       item;
  while (std::getline(ss, item, ',')) {
    char *end = nullptr;
    errno     = 0;
    T v       = conv(item.c_str(), &end);
    while (end && *end == ' ') ++end;
    TUMBLER_CHECK_INPUT(!item.empty() && end && *end == '\0' && errno == 0, "%s: cannot read '%s' in the list '%s' as a number", option, item.c_str(),
                        text.c_str());
    out->push_back(v);
  }
  TUMBLER_CHECK_INPUT(!out->empty(), "%s: empty list", option);
  PetscFunctionReturn(0);
}

PetscErrorCode parse_real_list(const char *option, const std::string &text, std::vector<double> *out)
{
  return parse_list<double>(option, text, out, [](const char *s, char **e) { return std::strtod(s, e); });
}

PetscErrorCode parse_int_list(const char *option, const std::string &text, std::vector<PetscInt> *out)
{
  return parse_list<PetscInt>(option, text, out, [](const char *s, char **e) { return (PetscInt)std::strtoll(s, e, 10); });
}

std::string format_list(const std::vector<double> &v)
{
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + num(x);
  return s;
}

std::string format_list(const std::vector<PetscInt> &v)
{
  std::string s;
  for (PetscInt x : v) s += (s.empty() ? "" : ",") + std::to_string((long long)x);
  return s;
}

std::string help(const char *text, const char *unit) { return std::string(text) + " [" + unit + "]"; }

PetscErrorCode refuse_unused_options()
{
  PetscFunctionBeginUser;
  // read by PETSc itself at PetscFinalize or lazily, never by the run's set-up
  static const char *const petsc_own[] = {"options_left",
                                          "options_view",
                                          "options_monitor",
                                          "options_monitor_cancel",
                                          "log_view",
                                          "log_view_memory",
                                          "log_view_gpu_time",
                                          "log_all",
                                          "log_trace",
                                          "log_exclude",
                                          "malloc_debug",
                                          "malloc_dump",
                                          "malloc_view",
                                          "malloc_test",
                                          "memory_view",
                                          "objects_dump",
                                          "on_error_abort",
                                          "on_error_attach_debugger",
                                          "fp_trap",
                                          "info",
                                          "history",
                                          "no_signal_handler",
                                          "check_pointer_intensity",
                                          "checkstack",
                                          "get_total_flops",
                                          "help"};
  PetscInt                 n;
  char                   **names, **values;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  std::string list;
  int         count = 0;
  for (PetscInt i = 0; i < n; ++i) {
    bool own = false;
    for (const char *o : petsc_own) own = own || std::strcmp(names[i], o) == 0;
    if (own) continue;
    list += std::string(count ? ", -" : "-") + names[i] + (values[i] ? std::string(" ") + values[i] : std::string());
    ++count;
  }
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  TUMBLER_CHECK_INPUT(count == 0,
                      "%s: %s that no part of this run reads (a spelling mistake, or an option of a part this run does not build, e.g. -fluid_* with -fluid "
                      "none); -help lists every option",
                      list.c_str(), count == 1 ? "an option" : "options");
  PetscFunctionReturn(0);
}

} // namespace tumbler::options

/// @file
/// @brief Models chosen by name: one registry per model family.
///
/// A family (rolling resistance, drag law, deposition kernel, decomposition, run phase, ...)
/// keeps a Registry<Entry>, made in one function of the family's own registry file (one line
/// per model: drag_registry.cpp, contact_registry.cpp, ...). Lookup by a wrong name is an input
/// error that lists the valid names.
#pragma once
#include <petscsys.h>
#include <string>
#include <utility>
#include <vector>

namespace tumbler {

template <class Entry> class Registry {
public:
  explicit Registry(std::string family) : family_(std::move(family)) {}

  /// Registers @p entry under @p name with a one-line @p description (shown by -help).
  void add(const std::string &name, const std::string &description, Entry entry) { items_.push_back({name, description, std::move(entry)}); }

  /// Looks @p name up; on failure the error names @p option, the value and the valid names.
  PetscErrorCode find(const char *option, const std::string &name, const Entry **out) const
  {
    PetscFunctionBeginUser;
    *out = nullptr;
    for (const auto &it : items_)
      if (it.name == name) *out = &it.entry;
    PetscCheck(*out, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "%s: unknown %s '%s'; valid choices: %s", option, family_.c_str(), name.c_str(), names().c_str());
    PetscFunctionReturn(0);
  }

  /// Comma-separated names, in registration order.
  std::string names() const
  {
    std::string s;
    for (const auto &it : items_) s += (s.empty() ? "" : ", ") + it.name;
    return s;
  }

  /// Names for PetscOptionsEList (pointers stay valid while the registry lives).
  std::vector<const char *> c_names() const
  {
    std::vector<const char *> v;
    for (const auto &it : items_) v.push_back(it.name.c_str());
    return v;
  }

  /// "name: description" lines, for help texts and summaries.
  std::string describe() const
  {
    std::string s;
    for (const auto &it : items_) s += "  " + it.name + ": " + it.description + "\n";
    return s;
  }

  const std::string &family() const { return family_; }

private:
  struct Item {
    std::string name, description;
    Entry       entry;
  };
  std::string       family_;
  std::vector<Item> items_;
};

} // namespace tumbler

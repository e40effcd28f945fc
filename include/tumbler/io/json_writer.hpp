/// @file
/// @brief A small streaming JSON builder for summary.json and the analysis tool's output.
///
/// Calls chain: `j.begin_object().field("D", 3.2).key("M").begin_array().value(0.3)...`.
/// Reals are written in their shortest round-trip form; NaN and infinities (not JSON)
/// become null. Strings are escaped (quotes, backslash, control characters); UTF-8 bytes
/// pass through. Misuse (a value without a key inside an object, unbalanced end_*) does not
/// throw: it is remembered and reported as a PETSc error by finish() or write().
#pragma once
#include <cstdint>
#include <petscsys.h>
#include <string>
#include <type_traits>
#include <vector>

namespace tumbler::io {

class JsonWriter {
public:
  /// @param indent spaces per nesting level; 0 writes everything on one line.
  explicit JsonWriter(int indent = 2) : indent_(indent) {}

  JsonWriter &begin_object();
  JsonWriter &end_object();
  JsonWriter &begin_array();
  JsonWriter &end_array();
  /// Names the next value; only inside an object.
  JsonWriter &key(const std::string &k);

  JsonWriter &value(double v); ///< NaN/inf -> null
  JsonWriter &value(bool v);
  /// Any integer type (int, PetscInt, std::size_t, std::int64_t, ...), written exactly.
  template <class T, std::enable_if_t<std::is_integral<T>::value && !std::is_same<T, bool>::value, int> = 0> JsonWriter &value(T v)
  {
    return std::is_signed<T>::value ? value_signed(static_cast<std::int64_t>(v)) : value_unsigned(static_cast<std::uint64_t>(v));
  }
  JsonWriter &value(const std::string &v);
  JsonWriter &value(const char *v) { return value(std::string(v ? v : "")); }
  JsonWriter &value(const std::vector<double> &v);
  JsonWriter &value(const std::vector<std::int64_t> &v);
  JsonWriter &value(const std::vector<std::string> &v);
  JsonWriter &null();

  /// key(k) then value(v).
  template <class T> JsonWriter &field(const std::string &k, const T &v) { return key(k).value(v); }

  /// The text so far (complete only once the outermost container is closed).
  const std::string &str() const { return out_; }
  /// Checks that exactly one complete value was written without misuse; copies the text.
  PetscErrorCode finish(std::string *text) const;
  /// finish(), then writes the text (with a final newline) to @p path atomically. Not collective.
  PetscErrorCode write(const std::string &path) const;

  /// @p s as a quoted, escaped JSON string.
  static std::string quote(const std::string &s);

private:
  struct Level {
    bool object;
    bool empty     = true;
    bool has_key   = false;
    bool multiline = false; ///< a child started on its own line
  };
  JsonWriter &value_signed(std::int64_t v);
  JsonWriter &value_unsigned(std::uint64_t v);
  void        before_value(bool container);
  void        newline(std::size_t depth);
  void        fail(const std::string &why)
  {
    if (error_.empty()) error_ = why;
  }

  int                indent_;
  std::string        out_;
  std::vector<Level> stack_;
  bool               done_ = false; ///< top-level value complete
  std::string        error_;
};

} // namespace tumbler::io

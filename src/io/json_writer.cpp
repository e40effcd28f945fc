#include "tumbler/io/json_writer.hpp"
#include "tumbler/io/atomic_file.hpp"
#include "tumbler/io/number_format.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace tumbler::io {

std::string JsonWriter::quote(const std::string &s)
{
  std::string q = "\"";
  for (unsigned char c : s) {
    switch (c) {
    case '"': q += "\\\""; break;
    case '\\': q += "\\\\"; break;
    case '\b': q += "\\b"; break;
    case '\f': q += "\\f"; break;
    case '\n': q += "\\n"; break;
    case '\r': q += "\\r"; break;
    case '\t': q += "\\t"; break;
    default:
      if (c < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", c);
        q += buf;
      } else q += static_cast<char>(c);
    }
  }
  return q + "\"";
}

void JsonWriter::newline(std::size_t depth)
{
  if (indent_ <= 0) return;
  out_ += '\n';
  out_.append(depth * indent_, ' ');
}

// Objects put each member on its own line; arrays stay on one line unless an element is
// itself a container (lists of numbers stay readable, lists of records do not collapse).
void JsonWriter::before_value(bool container)
{
  if (stack_.empty()) {
    if (done_) fail("a second top-level value");
    return;
  }
  Level &l = stack_.back();
  if (l.object) {
    if (!l.has_key) fail("a value inside an object without a key");
    l.has_key = false;
    return; // key() already wrote the separator and the newline
  }
  if (!l.empty) out_ += indent_ > 0 && !container ? ", " : ",";
  l.empty = false;
  if (container) {
    l.multiline = true;
    newline(stack_.size());
  }
}

JsonWriter &JsonWriter::key(const std::string &k)
{
  if (stack_.empty() || !stack_.back().object) {
    fail("key '" + k + "' outside an object");
    return *this;
  }
  Level &l = stack_.back();
  if (l.has_key) fail("key '" + k + "' right after another key");
  if (!l.empty) out_ += ',';
  l.empty   = false;
  l.has_key = true;
  newline(stack_.size());
  out_ += quote(k);
  out_ += indent_ > 0 ? ": " : ":";
  return *this;
}

JsonWriter &JsonWriter::begin_object()
{
  before_value(true);
  out_ += '{';
  stack_.push_back({true});
  return *this;
}

JsonWriter &JsonWriter::begin_array()
{
  before_value(true);
  out_ += '[';
  stack_.push_back({false});
  return *this;
}

JsonWriter &JsonWriter::end_object()
{
  if (stack_.empty() || !stack_.back().object) {
    fail("end_object() without a matching begin_object()");
    return *this;
  }
  if (stack_.back().has_key) fail("a key without a value at the end of an object");
  const bool empty = stack_.back().empty;
  stack_.pop_back();
  if (!empty) newline(stack_.size());
  out_ += '}';
  if (stack_.empty()) done_ = true;
  return *this;
}

JsonWriter &JsonWriter::end_array()
{
  if (stack_.empty() || stack_.back().object) {
    fail("end_array() without a matching begin_array()");
    return *this;
  }
  const bool multiline = stack_.back().multiline;
  stack_.pop_back();
  if (multiline) newline(stack_.size());
  out_ += ']';
  if (stack_.empty()) done_ = true;
  return *this;
}

JsonWriter &JsonWriter::value(double v)
{
  if (!std::isfinite(v)) return null();
  before_value(false);
  append_double(&out_, v);
  if (stack_.empty()) done_ = true;
  return *this;
}

JsonWriter &JsonWriter::value_unsigned(std::uint64_t v)
{
  before_value(false);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%" PRIu64, v);
  out_ += buf;
  if (stack_.empty()) done_ = true;
  return *this;
}

JsonWriter &JsonWriter::value_signed(std::int64_t v)
{
  before_value(false);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%" PRId64, v);
  out_ += buf;
  if (stack_.empty()) done_ = true;
  return *this;
}

JsonWriter &JsonWriter::value(bool v)
{
  before_value(false);
  out_ += v ? "true" : "false";
  if (stack_.empty()) done_ = true;
  return *this;
}

JsonWriter &JsonWriter::value(const std::string &v)
{
  before_value(false);
  out_ += quote(v);
  if (stack_.empty()) done_ = true;
  return *this;
}

JsonWriter &JsonWriter::null()
{
  before_value(false);
  out_ += "null";
  if (stack_.empty()) done_ = true;
  return *this;
}

JsonWriter &JsonWriter::value(const std::vector<double> &v)
{
  begin_array();
  for (double x : v) value(x);
  return end_array();
}

JsonWriter &JsonWriter::value(const std::vector<std::int64_t> &v)
{
  begin_array();
  for (std::int64_t x : v) value(x);
  return end_array();
}

JsonWriter &JsonWriter::value(const std::vector<std::string> &v)
{
  begin_array();
  for (const std::string &x : v) value(x);
  return end_array();
}

PetscErrorCode JsonWriter::finish(std::string *text) const
{
  PetscFunctionBeginUser;
  PetscCheck(error_.empty(), PETSC_COMM_SELF, PETSC_ERR_ORDER, "JSON built out of order: %s", error_.c_str());
  PetscCheck(stack_.empty() && done_, PETSC_COMM_SELF, PETSC_ERR_ORDER, "JSON incomplete: %zu container(s) still open%s", stack_.size(),
             done_ || !stack_.empty() ? "" : " (nothing written)");
  if (text) *text = out_;
  PetscFunctionReturn(0);
}

PetscErrorCode JsonWriter::write(const std::string &path) const
{
  std::string text;
  PetscFunctionBeginUser;
  PetscCall(finish(&text));
  PetscCall(write_text_atomically(path, text + "\n"));
  PetscFunctionReturn(0);
}

} // namespace tumbler::io

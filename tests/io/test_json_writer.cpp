#include "io_test_util.hpp"
#include "tumbler/io/atomic_file.hpp"
#include "tumbler/io/json_writer.hpp"
#include "tumbler/io/number_format.hpp"
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>

using namespace tumbler::io;
using tumbler::io::testing::ErrorCapture;
using tumbler::io::testing::TempDir;

TEST_CASE("reals print in their shortest form that reads back bit for bit", "[unit][io]")
{
  CHECK(format_double(0.1) == "0.1");
  CHECK(format_double(-0.0) == "-0");
  CHECK(format_double(1e300) == "1e+300");
  CHECK(format_double(std::nan("")) == "nan");
  CHECK(format_double(-HUGE_VAL) == "-inf");
  const double hard[] = {1.0 / 3.0, 2.0 / 3.0 * 1e-310, std::nextafter(1.0, 2.0), 5e-324, std::numeric_limits<double>::max(), -123456.789e-7};
  for (double v : hard) {
    const std::string s = format_double(v);
    const double      r = std::strtod(s.c_str(), nullptr);
    CHECK(std::memcmp(&r, &v, sizeof v) == 0);
  }
}

TEST_CASE("atomic text files replace the target whole and leave no temporary", "[unit][io]")
{
  TempDir           dir(PETSC_COMM_SELF);
  const std::string p = dir.file("a.txt");
  REQUIRE(write_text_atomically(p, "first\n") == 0);
  REQUIRE(write_text_atomically(p, "second\n", true) == 0);
  CHECK(testing::read_text(p) == "second\n");
  CHECK_FALSE(std::filesystem::exists(temporary_name(p)));
  CHECK(temporary_name("out/run/summary.json") == "out/run/.summary.json.tmp");
  {
    AtomicFile f;
    REQUIRE(f.open(p) == 0);
    std::fputs("half", f.file());
    // dies without commit(): the old file stays
  }
  CHECK(testing::read_text(p) == "second\n");
  CHECK_FALSE(std::filesystem::exists(temporary_name(p)));
  REQUIRE(ensure_directory(dir.file("x/y/z")) == 0);
  CHECK(std::filesystem::is_directory(dir.file("x/y/z")));
  ErrorCapture err;
  CHECK(write_text_atomically(dir.file("missing/dir/a.txt"), "x") == PETSC_ERR_FILE_OPEN);
  CHECK(err.message().find("missing/dir") != std::string::npos);
  CHECK(ensure_directory(p) == PETSC_ERR_FILE_WRITE);
}

TEST_CASE("JSON output parses and holds the values written", "[unit][io]")
{
  TempDir    dir(PETSC_COMM_SELF);
  JsonWriter j;
  j.begin_object()
      .field("name", std::string("drum \"A\"\\ tab\t nl\n ctl\x01 é"))
      .field("D", 3.25)
      .field("tiny", 5e-324)
      .field("third", 1.0 / 3.0)
      .field("nan", std::nan(""))
      .field("inf", HUGE_VAL)
      .field("steps", static_cast<std::int64_t>(1) << 53)
      .field("dry", false)
      .field("grains", std::size_t(28548))
      .field("rank", PetscInt(-3))
      .field("big", std::uint64_t(18446744073709551615ULL))
      .field("species", std::vector<std::string>{"pom", "glass"})
      .field("M", std::vector<double>{0.3, 0.31, std::nan("")})
      .key("empty_obj")
      .begin_object()
      .end_object()
      .key("empty_arr")
      .begin_array()
      .end_array()
      .key("vortices")
      .begin_array();
  for (int i = 0; i < 2; ++i) j.begin_object().field("x", 0.01 * i).field("area", 1e-6).end_object();
  j.end_array().key("none").null().end_object();
  const std::string path = dir.file("summary.json");
  REQUIRE(j.write(path) == 0);
  const char *check = R"(import json, sys, math
d = json.load(open(sys.argv[1], encoding="utf-8"))
assert d["name"] == 'drum "A"\\ tab\t nl\n ctl\x01 \u00e9', repr(d["name"])
assert d["D"] == 3.25 and d["tiny"] == 5e-324 and d["third"] == 1.0/3.0
assert d["nan"] is None and d["inf"] is None and d["none"] is None
assert d["steps"] == 2**53 and d["dry"] is False
assert d["grains"] == 28548 and d["rank"] == -3 and d["big"] == 2**64 - 1
assert d["species"] == ["pom", "glass"]
assert d["M"] == [0.3, 0.31, None]
assert d["empty_obj"] == {} and d["empty_arr"] == []
assert [v["x"] for v in d["vortices"]] == [0.0, 0.01]
)";
  CHECK(testing::python_check(dir.path(), check, {path}));
  JsonWriter compact(0);
  compact.begin_array().value(1).value(true).value("a").end_array();
  CHECK(compact.str() == "[1,true,\"a\"]");
}

TEST_CASE("JSON misuse is reported, not written", "[unit][io]")
{
  ErrorCapture err;
  std::string  text;
  JsonWriter   a;
  a.begin_object().value(1.0).end_object();
  CHECK(a.finish(&text) == PETSC_ERR_ORDER);
  CHECK(err.message().find("without a key") != std::string::npos);
  JsonWriter b;
  b.begin_object().key("x");
  CHECK(b.finish(&text) == PETSC_ERR_ORDER);
  JsonWriter c;
  c.begin_array().end_object();
  CHECK(c.finish(&text) == PETSC_ERR_ORDER);
  JsonWriter d;
  d.value(1.0).value(2.0);
  CHECK(d.finish(&text) == PETSC_ERR_ORDER);
  JsonWriter e;
  CHECK(e.finish(&text) == PETSC_ERR_ORDER);
}

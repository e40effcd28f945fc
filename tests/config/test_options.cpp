#include "tumbler/config/options.hpp"
#include "tumbler/config/registry.hpp"
#include <catch2/catch.hpp>

using namespace tumbler;

TEST_CASE("real lists parse and reject malformed entries", "[unit][config]")
{
  std::vector<double> v;
  REQUIRE(options::parse_real_list("-x", "1.5,2e-3, 7", &v) == 0);
  REQUIRE(v.size() == 3);
  CHECK(v[1] == Approx(2e-3));
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  CHECK(options::parse_real_list("-x", "1.5,abc", &v) == PETSC_ERR_USER_INPUT);
  CHECK(options::parse_real_list("-x", "1.5,,2", &v) == PETSC_ERR_USER_INPUT);
  CHECK(options::check_range("-x", -1.0, options::Range::positive(), "m") == PETSC_ERR_USER_INPUT);
  CHECK(options::check_range("-x", 0.0, options::Range::positive(), "m") == PETSC_ERR_USER_INPUT);
  CHECK(options::check_range("-x", 0.0, options::Range::non_negative(), "m") == 0);
  PetscPopErrorHandler();
}

TEST_CASE("registry lists the valid names on a typo", "[unit][config]")
{
  Registry<int> r("normal contact model");
  r.add("hertz", "Hertz", 1);
  r.add("hooke", "linear", 2);
  const int *e = nullptr;
  REQUIRE(r.find("-contact_normal_type", "hooke", &e) == 0);
  CHECK(*e == 2);
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  CHECK(r.find("-contact_normal_type", "hertzz", &e) == PETSC_ERR_USER_INPUT);
  PetscPopErrorHandler();
  CHECK(r.names() == "hertz, hooke");
}

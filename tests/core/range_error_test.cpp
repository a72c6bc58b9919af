// core/range_error.hpp: the one "outside the allowed range" message of the engine, rigs and service.
#include <gtest/gtest.h>

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/material.hpp"
#include "core/range_error.hpp"

namespace soilcal::core {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

TEST(RangeError, NumbersPrintAsSixSignificantDigits) {
  EXPECT_EQ(format_number(0.0), "0");
  EXPECT_EQ(format_number(1e-7), "1e-07");  // std::to_string would print "0.000000"
  EXPECT_EQ(format_number(0.0001), "0.0001");
  EXPECT_EQ(format_number(1e9), "1e+09");
  EXPECT_EQ(format_number(2.5e-3), "0.0025");
  EXPECT_EQ(format_number(1.0 / 3.0), "0.333333");
  EXPECT_EQ(format_number(-0.5), "-0.5");
  EXPECT_EQ(format_number(inf), "inf");
  EXPECT_EQ(format_number(-inf), "-inf");
  EXPECT_EQ(format_number(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(RangeError, IntegersPrintExactly) {
  EXPECT_EQ(format_number(1234567), "1234567");
  EXPECT_EQ(format_number(std::size_t{50'000'001}), "50000001");
}

TEST(RangeError, TheCallerChoosesTheBracketKind) {
  EXPECT_EQ(interval_text({'(', 0, inf, ')'}), "(0, inf)");
  EXPECT_EQ(interval_text({'[', 0, 1, ']'}), "[0, 1]");
  EXPECT_EQ(interval_text({'(', -1, 0.5, ')'}), "(-1, 0.5)");
  EXPECT_EQ(interval_text({'[', 1, 5e7, ']'}), "[1, 5e+07]");
  EXPECT_EQ(interval_text({'{', 0, 1, '}'}), "{0, 1}");
}

TEST(RangeError, MessageNamesFieldValueAndRange) {
  EXPECT_EQ(out_of_range_message("bond.disk_radius_m", 0.0, {'(', 0, inf, ')'}),
            "bond.disk_radius_m = 0 is outside the allowed range (0, inf)");
  EXPECT_EQ(out_of_range_message("aor.fill_height_m", 2.0, "(0, cylinder_height_m)"),
            "aor.fill_height_m = 2 is outside the allowed range (0, cylinder_height_m)");
  try {
    throw_out_of_range("settings.threads", 0, {'[', 1, 2, ']'});
    FAIL() << "throw_out_of_range returned";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "settings.threads = 0 is outside the allowed range [1, 2]");
  }
}

// the engine's own validation uses it: a tiny modulus no longer prints as "0.000000"
TEST(RangeError, MaterialValidationPrintsSmallValuesReadably) {
  Material m;
  m.name = "soil";
  m.youngs_modulus_Pa = 1e7;
  m.poisson_ratio = 0.3;
  m.density_kg_m3 = -1e-7;
  try {
    validate(m);
    FAIL() << "a negative density was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "material 'soil'.density_kg_m3 = -1e-07 is outside the allowed range (0, inf)");
  }
}

}  // namespace
}  // namespace soilcal::core

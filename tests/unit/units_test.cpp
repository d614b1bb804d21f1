#include "mathchan/units.hpp"

#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mathchan/error.hpp"

using mathchan::parse_unit;
using mathchan::unit_conversion;
using mathchan::units_compatible;
using ::testing::HasSubstr;

TEST(Units, SpeedConversions) {
  EXPECT_NEAR(unit_conversion("km/h", "m/s").apply(36.0), 10.0, 1e-12);
  EXPECT_NEAR(unit_conversion("kmh", "m/s").apply(3.6), 1.0, 1e-12);
  EXPECT_NEAR(unit_conversion("knots", "km/h").apply(1.0), 1.852, 1e-12);
  EXPECT_NEAR(unit_conversion("mph", "m/s").apply(1.0), 0.44704, 1e-12);
}

TEST(Units, AngleAndRateConversions) {
  EXPECT_NEAR(unit_conversion("deg", "rad").apply(180.0), std::numbers::pi, 1e-15);
  EXPECT_NEAR(unit_conversion("deg/s", "rad/s").apply(90.0), std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(unit_conversion("\u00b0/s", "rad/s").apply(180.0), std::numbers::pi, 1e-15);
  EXPECT_NEAR(unit_conversion("\xb0/s", "deg/s").apply(5.0), 5.0, 1e-15);
}

TEST(Units, AccelerationInG) {
  EXPECT_NEAR(unit_conversion("g", "m/s^2").apply(1.0), 9.80665, 1e-12);
  EXPECT_NEAR(unit_conversion("m/s\u00b2", "g").apply(9.80665), 1.0, 1e-12);
  EXPECT_NEAR(unit_conversion("m/s2", "m/s^2").apply(2.0), 2.0, 1e-12);
}

TEST(Units, TemperatureHasOffset) {
  EXPECT_NEAR(unit_conversion("\u00b0C", "K").apply(0.0), 273.15, 1e-12);
  EXPECT_NEAR(unit_conversion("\xb0"
                              "C",
                              "\u00b0C")
                  .apply(21.5),
              21.5, 1e-12);
  EXPECT_NEAR(unit_conversion("\u00b0F", "\u00b0C").apply(212.0), 100.0, 1e-9);
}

TEST(Units, PressureTorqueAndRatio) {
  EXPECT_NEAR(unit_conversion("bar", "kPa").apply(1.0), 100.0, 1e-9);
  EXPECT_NEAR(unit_conversion("Nm", "N*m").apply(3.0), 3.0, 1e-12);
  EXPECT_NEAR(unit_conversion("%", "").apply(50.0), 0.5, 1e-12);
  EXPECT_NEAR(unit_conversion("daN", "N").apply(15.0), 150.0, 1e-12);
}

TEST(Units, CaseFoldedOnlyWhereUnambiguous) {
  EXPECT_TRUE(parse_unit("KM/H").has_value());
  EXPECT_TRUE(parse_unit("Hz").has_value());
  EXPECT_NEAR(parse_unit("G")->scale, 9.80665, 1e-12);
  EXPECT_NEAR(parse_unit("ms")->scale, 0.001, 1e-15);
}

TEST(Units, CompositeUnits) {
  EXPECT_TRUE(units_compatible("1/m", "1/km"));
  EXPECT_NEAR(unit_conversion("1/km", "1/m").apply(1.0), 0.001, 1e-15);
  EXPECT_TRUE(units_compatible("kg m^2", "kg*m^2"));
  EXPECT_TRUE(units_compatible("/s", "Hz"));
}

TEST(Units, IncompatibleDimensionsNameBothUnits) {
  try {
    (void)unit_conversion("km/h", "deg/s");
    FAIL() << "expected an error";
  } catch (const mathchan::OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot convert 'km/h' (length/time) to 'deg/s' (angle/time)"));
  }
}

TEST(Units, UnknownUnitIsNamed) {
  EXPECT_FALSE(parse_unit("furlongs").has_value());
  try {
    (void)unit_conversion("furlongs", "m");
    FAIL() << "expected an error";
  } catch (const mathchan::OperatorError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown unit 'furlongs'"));
  }
}

TEST(Units, EmptyIsDimensionless) {
  EXPECT_TRUE(units_compatible("", "%"));
  EXPECT_FALSE(units_compatible("", "m"));
}

TEST(Units, ArcMinutesAndVoltsAsLogsWriteThem) {
  // VBOX latitude/longitude are total minutes of arc: 3141.68909263' = 52.3614848772 deg
  EXPECT_NEAR(unit_conversion("arcmin", "deg").apply(3141.68909263), 52.3614848771667, 1e-12);
  EXPECT_NEAR(unit_conversion("arcmin", "rad").apply(60.0), std::numbers::pi / 180.0, 1e-15);
  EXPECT_FALSE(units_compatible("arcmin", "s")) << "minutes of arc are not minutes of time";
  EXPECT_TRUE(units_compatible("volts", "W/A"));
  EXPECT_NEAR(unit_conversion("volts", "V").apply(1.25), 1.25, 1e-15);
}

TEST(Units, MilliVoltsAndMilliAmpsKeepTheirCase) {
  EXPECT_NEAR(unit_conversion("mV", "V").apply(1500.0), 1.5, 1e-12);
  EXPECT_NEAR(unit_conversion("mA", "A").apply(20.0), 0.02, 1e-12);
}

// Values (spec 5): kind-sensitive equality (QUIRK-7), FIX-14 bit comparison, printing.
#include <gtest/gtest.h>

#include <cmath>

#include "core/eval/value.h"

using namespace acumen;

TEST(Value, EqualityIsKindSensitive) {
  EXPECT_FALSE(Value::integer(1) == Value::real(1.0));  // QUIRK-7
  EXPECT_TRUE(Value::real(0.0) == Value::real(-0.0));
  EXPECT_FALSE(Value::real(NAN) == Value::real(NAN));
  EXPECT_TRUE(Value::string("Fly") == Value::string("Fly"));
  EXPECT_FALSE(Value::string("Fly") == Value::string("fly"));
  EXPECT_TRUE(Value::vector({Value::integer(1), Value::string("a")}) ==
              Value::vector({Value::integer(1), Value::string("a")}));
  EXPECT_FALSE(Value::vector({Value::integer(1)}) == Value::vector({Value::real(1)}));
  EXPECT_FALSE(Value::vector({Value::integer(1)}) ==
               Value::vector({Value::integer(1), Value::integer(2)}));
  EXPECT_TRUE(Value::object(3) == Value::object(3));
  EXPECT_FALSE(Value::object(3) == Value::object(4));
  EXPECT_FALSE(Value::boolean(true) == Value::integer(1));
}

TEST(Value, SameBitsComparesDoublesByPattern) {
  EXPECT_TRUE(Value::sameBits(Value::real(NAN), Value::real(NAN)));  // FIX-14
  EXPECT_FALSE(Value::sameBits(Value::real(0.0), Value::real(-0.0)));
  EXPECT_TRUE(
      Value::sameBits(Value::vector({Value::real(NAN)}), Value::vector({Value::real(NAN)})));
}

TEST(Value, JavaDoubleFormatting) {
  EXPECT_EQ(formatDouble(0.01), "0.01");
  EXPECT_EQ(formatDouble(1.0e-4), "1.0E-4");
  EXPECT_EQ(formatDouble(10.009999999999831), "10.009999999999831");
  EXPECT_EQ(formatDouble(3.0), "3.0");
  EXPECT_EQ(formatDouble(1e7), "1.0E7");
  EXPECT_EQ(formatDouble(9999999.0), "9999999.0");
  EXPECT_EQ(formatDouble(0.001), "0.001");
  EXPECT_EQ(formatDouble(-2.5), "-2.5");
  EXPECT_EQ(formatDouble(NAN), "NaN");
  EXPECT_EQ(formatDouble(-INFINITY), "-Infinity");
  EXPECT_EQ(formatDouble(6.02e23), "6.02E23");
}

TEST(Value, SourceForm) {
  EXPECT_EQ(formatValue(Value::vector({Value::integer(1), Value::real(2.5), Value::string("a")})),
            "[1, 2.5, \"a\"]");
  EXPECT_EQ(formatValue(Value::resultType(ResultType::Continuous)), "@Continuous");
  EXPECT_EQ(formatValue(Value::none()), "#none");
  EXPECT_EQ(formatValue(Value::boolean(false)), "false");
  std::string cls = "Ball";
  EXPECT_EQ(formatValue(Value::className(&cls)), "Ball");
  EXPECT_EQ(
      formatValue(Value::list({Value::object(1)}), [](uint32_t) { return std::string("#0.1"); }),
      "#0.1::nil");
}

// replaceDamperTable (damper_calibration.h): the calibrated vehicle file is the input file with only its
// [damper] table replaced; every other table, key and comment survives.
#include <gtest/gtest.h>

#include <string>

#include "lpvfe/error.h"
#include "lpvfe/ident/damper_calibration.h"

namespace lpvfe::ident {
namespace {

const std::string kFile =
    "# my car\n"
    "[vehicle]\n"
    "m_s = 2.27  # kg\n"
    "\n"
    "[damper]  # old\n"
    "k_nom = 1.0\n"
    "force_max = 21.0\n"
    "\n"
    "# the spring of my car\n"
    "[spring]\n"
    "k_s3 = 5.0\n"
    "\n"
    "[corners.front-left.damper]\n"
    "c_nom = 55.0\n";

TEST(VehicleFileRewrite, ReplacesOnlyTheDamperTable) {
  const std::string text = replaceDamperTable(kFile, "[damper]\nk_nom = 2.0\n", "car.toml");
  EXPECT_EQ(text,
            "# my car\n"
            "[vehicle]\n"
            "m_s = 2.27  # kg\n"
            "\n"
            "[damper]\n"
            "k_nom = 2.0\n"
            "\n"
            "# the spring of my car\n"
            "[spring]\n"
            "k_s3 = 5.0\n"
            "\n"
            "[corners.front-left.damper]\n"
            "c_nom = 55.0\n");
}

TEST(VehicleFileRewrite, DamperTableAtTheEndOfTheFile) {
  const std::string text = replaceDamperTable("[vehicle]\nm_s = 1.0\n[ damper ]\nk_nom = 1.0", "[damper]\nk_nom = 3.0\n", "x");
  EXPECT_EQ(text, "[vehicle]\nm_s = 1.0\n[damper]\nk_nom = 3.0\n");
}

TEST(VehicleFileRewrite, AFileWithoutADamperHeaderIsRefusedNamingIt) {
  try {
    replaceDamperTable("[vehicle]\nm_s = 1.0\ndamper = { k_nom = 1.0 }\n", "[damper]\n", "inline.toml");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("inline.toml"), std::string::npos) << message;
    EXPECT_NE(message.find("[damper]"), std::string::npos) << message;
  }
  // [corners.front-left.damper] is not the base [damper] table.
  EXPECT_THROW(replaceDamperTable("[corners.front-left.damper]\nc_nom = 1.0\n", "[damper]\n", "c.toml"), InputError);
}

}  // namespace
}  // namespace lpvfe::ident

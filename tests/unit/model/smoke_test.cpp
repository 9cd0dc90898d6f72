#include <gtest/gtest.h>
#include "legwheel/mass_properties.hpp"
TEST(Smoke, Builds) { SUCCEED(); }

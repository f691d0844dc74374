#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dor/core/Params.hpp"

TEST(Params, DefaultsValidate) { EXPECT_TRUE(dor::PipelineParams{}.validate().empty()); }

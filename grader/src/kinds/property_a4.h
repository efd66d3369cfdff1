#pragma once
// The property tests of assignment 4's C++ functions (property_a4.cpp), which property
// tests of the rubric reach through gradeProperty (property_test.cpp).
#include "grading/options.h"
#include "grading/result.h"
#include "rubric/rubric.h"

namespace cg::grader {

// Grades `test` and returns true when its function is one of assignment 4's
// (tableLookup, tabulatedBrdf, shBasis, shIrradiance, …); false leaves it to gradeProperty.
bool gradePropertyA4(const RubricTest& test, const GradeOptions& options, TestResult& result);

}  // namespace cg::grader

#pragma once
// The kinds of test the rubric knows, each graded and blessed in its own file.
#include "cg/fit.h"
#include "grading/options.h"
#include "grading/result.h"
#include "rubric/rubric.h"

namespace cg::grader {

// numeric_test.cpp: a contract function at stored inputs against the solution's values.
void gradeNumeric(const RubricTest& test, const GradeOptions& options, TestResult& result);
BlessOutcome blessNumeric(const RubricTest& test, const GradeOptions& options);

// image_test.cpp: a rendered scene against its reference image.
void gradeImage(const RubricTest& test, const GradeOptions& options, TestResult& result);
BlessOutcome blessImage(const RubricTest& test, const GradeOptions& options);

// property_test.cpp: properties that need no reference (reciprocity, energy, ...).
void gradeProperty(const RubricTest& test, const GradeOptions& options, TestResult& result);

// fit_test.cpp: a model fitted to a built-in table with the submission's fitResidual,
// against the solution's fit. The worker makes the same table and options from these.
void gradeFit(const RubricTest& test, const GradeOptions& options, TestResult& result);
BlessOutcome blessFit(const RubricTest& test, const GradeOptions& options);
MeasuredBrdf fitGradingTable(FitModel model);
FitOptions fitGradingOptions(FitModel model);

}  // namespace cg::grader

#pragma once
// The HTML report's stylesheet: grader/src/reports/report.css, embedded when the grader is
// built (grader/html_report.cmake makes report_css.cpp from it), so that index.html holds
// its style and needs no other file.

namespace cg::grader {

extern const char kReportCss[];

}  // namespace cg::grader

# The HTML report (grader/src/reports/html_report.cpp): one self-contained index.html per run,
# part of the grader library so that cg-grade and the tests share it.
target_sources(cg_grader PRIVATE src/reports/html_report.cpp)

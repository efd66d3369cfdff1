# The HTML report (grader/src/reports/html_report.cpp): one self-contained index.html per run,
# part of the grader library so that cg-grade and the tests share it.
#
# Its stylesheet is a file of its own, grader/src/reports/report.css, so that it reads and
# is edited as CSS. It is embedded as a C++ raw string: report_css.cpp is made from it,
# byte for byte, in the build folder, and CMake runs again when report.css changes, so a
# build always holds the stylesheet as it is and the same report.css makes the same report.
set(_cg_report_css "${CMAKE_CURRENT_SOURCE_DIR}/src/reports/report.css")
file(READ "${_cg_report_css}" REPORT_CSS)
string(FIND "${REPORT_CSS}" ")css\"" _cg_raw_string_end)
if(NOT _cg_raw_string_end EQUAL -1)
  message(FATAL_ERROR "${_cg_report_css} holds )css\", which would end the raw string it is embedded in")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_cg_report_css}")
configure_file(src/reports/report_css.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/report_css.cpp" @ONLY)
target_sources(cg_grader PRIVATE src/reports/html_report.cpp src/reports/embed.cpp
                                 "${CMAKE_CURRENT_BINARY_DIR}/report_css.cpp")

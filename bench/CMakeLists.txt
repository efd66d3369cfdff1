# Benchmarks: error against run time of each approximation the project offers,
# printed as Markdown tables. They measure; they do not assert (tests/ does that).

# Estimators of the directional albedo: uniform, cosine, lobe, stratified MIS, and the
# grader's deterministic product rule.
add_executable(bench-albedo albedo_estimators.cpp)
target_link_libraries(bench-albedo PRIVATE cg cg_grader CLI11::CLI11)
cg_warnings(bench-albedo)

# Schlick's approximation against the exact Fresnel reflectance of dielectrics and conductors.
add_executable(bench-fresnel fresnel_schlick.cpp)
target_link_libraries(bench-fresnel PRIVATE cg cg_grader CLI11::CLI11)
cg_warnings(bench-fresnel)

# The software rasterizer's frame times on spheres of 16 thousand and 1 million triangles.
add_executable(bench-raster raster_bench.cpp)
target_link_libraries(bench-raster PRIVATE cg CLI11::CLI11)
cg_warnings(bench-raster)

# Shading mode × tessellation against an analytic per-pixel reference (Phong shading of
# the exact sphere): error and frame time of flat, Gouraud and Phong shading.
add_executable(bench-shading shading_error.cpp)
target_link_libraries(bench-shading PRIVATE cg CLI11::CLI11)
cg_warnings(bench-shading)

# The software rasterizer against llvmpipe (OSMesa): frame times on the same scenes.
add_executable(bench-raster-vs-gl raster_vs_llvmpipe.cpp)
target_link_libraries(bench-raster-vs-gl PRIVATE cg CLI11::CLI11)
cg_warnings(bench-raster-vs-gl)

# The virtual gonioreflectometer's table of a Beckmann surface against Cook-Torrance with
# the V-cavity G and with Smith's G; and its noise against the rays it traces.
add_executable(bench-microfacet-vs-measured microfacet_vs_measured.cpp)
target_link_libraries(bench-microfacet-vs-measured PRIVATE cg CLI11::CLI11)
target_compile_definitions(bench-microfacet-vs-measured PRIVATE CG_BENCH_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
cg_warnings(bench-microfacet-vs-measured)
add_executable(bench-measure-noise measure_noise.cpp)
target_link_libraries(bench-measure-noise PRIVATE cg CLI11::CLI11)
cg_warnings(bench-measure-noise)

# Assignment 4: the fit's residual, parameter error and time against the cells it uses; a
# table's resolution and look-up filter against its error and time; SH order against the
# irradiance's error and time, next to brute-force quadrature.
add_executable(bench-fit-cells fit_cells.cpp)
target_link_libraries(bench-fit-cells PRIVATE cg CLI11::CLI11)
cg_warnings(bench-fit-cells)
add_executable(bench-table-lookup table_lookup.cpp)
target_link_libraries(bench-table-lookup PRIVATE cg CLI11::CLI11)
cg_warnings(bench-table-lookup)
add_executable(bench-sh-irradiance sh_irradiance.cpp)
target_link_libraries(bench-sh-irradiance PRIVATE cg CLI11::CLI11)
cg_warnings(bench-sh-irradiance)

# The environment light (cg/environment_light.h): bake time, each level's look-up error,
# its cost in a software frame of demo_metals_env.json.
add_executable(bench-environment environment_light.cpp)
target_link_libraries(bench-environment PRIVATE cg CLI11::CLI11)
target_compile_definitions(bench-environment PRIVATE CG_BENCH_SCENE_DIR="${CMAKE_SOURCE_DIR}/meshes/scenes")
cg_warnings(bench-environment)

# Smoke tests: the benchmarks run and print (their figures are read by people, not
# asserted; these machines are shared and noisy).
if(BUILD_TESTING)
  add_test(NAME "bench-albedo runs (quick)" COMMAND bench-albedo --quick)
  add_test(NAME "bench-fresnel runs (quick)" COMMAND bench-fresnel --quick)
  add_test(NAME "bench-raster runs (quick)" COMMAND bench-raster --quick)
  add_test(NAME "bench-shading runs (quick)" COMMAND bench-shading --quick)
  add_test(NAME "bench-raster-vs-gl runs (quick)" COMMAND bench-raster-vs-gl --quick)
  add_test(NAME "bench-fit-cells runs (quick)" COMMAND bench-fit-cells --quick)
  add_test(NAME "bench-table-lookup runs (quick)" COMMAND bench-table-lookup --quick)
  add_test(NAME "bench-sh-irradiance runs (quick)" COMMAND bench-sh-irradiance --quick)
  add_test(NAME "bench-environment runs (quick)" COMMAND bench-environment --quick)
  add_test(NAME "bench-microfacet-vs-measured runs (quick)" COMMAND bench-microfacet-vs-measured --quick)
  add_test(NAME "bench-measure-noise runs (quick)" COMMAND bench-measure-noise --quick)
  # cg-view's frame time, idle and beside a compile (view_frame_time.sh): quick, it runs
  # 10 frames idle, with no load, so that the script and cg-view's output stay in step.
  if(TARGET cg-view AND CG_HAVE_SOLUTIONS)
    add_test(NAME "bench view_frame_time.sh runs (quick)"
             COMMAND "${CMAKE_SOURCE_DIR}/bench/view_frame_time.sh" "${CMAKE_BINARY_DIR}" --quick)
  endif()
  # Issue 15's benches, on a few tests (a GL image among them) and one round: the per-test
  # fixed cost, the solutions' full grading (beside 1 busy loop per core, briefly) and a
  # class of 2 made-up submissions with this build's programs.
  if(CG_HAVE_SOLUTIONS)
    add_test(NAME "bench test_cost.sh runs (quick)"
             COMMAND "${CMAKE_SOURCE_DIR}/bench/test_cost.sh" "${CMAKE_BINARY_DIR}" --rounds 1
                     --only "A1T1.reflection.random,A3.materials.gl")
    add_test(NAME "bench grade_solutions.sh runs (quick)"
             COMMAND "${CMAKE_SOURCE_DIR}/bench/grade_solutions.sh" "${CMAKE_BINARY_DIR}" --rounds 1 --load 1
                     --only "A1T1.reflection.random")
    add_test(NAME "bench class_batch.sh runs (quick)"
             COMMAND "${CMAKE_SOURCE_DIR}/bench/class_batch.sh" 2 --build "${CMAKE_BINARY_DIR}" -j 2
                     --only "A1T1.reflection.random")
    set_tests_properties("bench class_batch.sh runs (quick)" PROPERTIES
                         ENVIRONMENT "CG_BENCH_DIR=${CMAKE_BINARY_DIR}/class-bench-quick")
  endif()
endif()

# What the handouts, READMEs and stubs tell a reader holds (tests/test_handouts.cpp): the
# handouts' points tables are the rubric's (scripts/handout-points.py), no file cites a
# Markdown file the repository does not have, and every path, program, preset, option and
# --only pattern they print exists. It runs the programs' --help and cg-grade --list.
cg_add_catch_test(test_handouts TIMEOUT 120)
add_dependencies(test_handouts cg-grade cg-render)

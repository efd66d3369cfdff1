# Packaging (tests/test_packaging.cpp): scripts/gradescope/stage_submission.py against
# crafted submissions (zip bombs, links, FIFOs, huge files), and run_autograder's
# results.json when staging or building fails. They run python3 and bash only, so they
# build nothing else and take seconds.
cg_add_catch_test(test_packaging TIMEOUT 120)

# The per-entry-point libFuzzer harnesses, fuzz/fuzz_<name>.c (docs/ROBUSTNESS.md, "Fuzzing per
# entry point"). Included by fuzz/CMakeLists.txt (the libFuzzer programs) and by
# cmake/auvmpc_robustness.cmake (their replay programs and ctests), so both build the same list;
# tools/fuzz_campaign.py reads it from here too.
set(AUVMPC_FUZZ_HARNESSES model gmres cgmres guidance schedule navigation autopilot world)

#!/usr/bin/env bash
# Runs the test suites and ends with one line "N passed, M failed[, K skipped]".
#   tools/run_tests.sh all | gtest | pytest | rostest
# Expects the environment `make test` gives it (install/setup.bash sourced,
# .venv/bin first on PATH). Exits non-zero when a test fails or a suite ran none.
set -uo pipefail
cd "$(dirname "$0")/.."

catkin_results=build/sorts/test_results
pytest_results=build/pytest_results
mkdir -p log
suites=("$@")
[[ ${#suites[@]} -eq 0 || ${suites[0]} == all ]] && suites=(gtest pytest rostest)

for suite in "${suites[@]}"; do
  case $suite in
    gtest)
      echo "[test] gtest: C++ unit tests (log: log/test-gtest.txt)"
      rm -f "$catkin_results"/sorts/gtest-*.xml
      make -C build/sorts run_tests_sorts_gtest > log/test-gtest.txt 2>&1
      grep -h "^\[ reference \]" log/test-gtest.txt || true
      ;;
    pytest)
      echo "[test] pytest: Python tests"
      rm -rf "$pytest_results"
      python3 -m pytest test/python -q -p no:cacheprovider --junitxml="$pytest_results/pytest.xml" \
        -o junit_family=xunit2 | tail -n 25
      ;;
    rostest)
      echo "[test] rostest: integration tests under a real roscore (log: log/test-rostest.txt)"
      rm -f "$catkin_results"/sorts/rostest-*.xml "$catkin_results"/sorts/rosunit-*.xml
      make -C build/sorts run_tests_sorts_rostest > log/test-rostest.txt 2>&1
      ;;
    *)
      echo "tools/run_tests.sh: unknown suite '$suite' (all, gtest, pytest, rostest)" >&2
      exit 2
      ;;
  esac
done

exec python3 tools/test_summary.py --suites "${suites[@]}" -- "$catkin_results/sorts" "$pytest_results"

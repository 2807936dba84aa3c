# The suite's fixtures for every test directory (pytest loads this file as the rootdir's conftest).
pytest_plugins = ["sgtesting.fixtures"]

# The outcomes that count as a test that ran (pytest's report categories).
RAN = ("passed", "failed", "error", "xfailed", "xpassed")


def pytest_addoption(parser):
    parser.addoption(
        "--all-skipped-status",
        type=int,
        default=None,
        metavar="STATUS",
        help="exit with STATUS when every test was skipped (ctest's SKIP_RETURN_CODE: Testing/CMakeLists.txt)",
    )


def pytest_sessionfinish(session, exitstatus):
    """A file whose tests were all skipped (or that skipped itself) ends with --all-skipped-status, which
    ctest reports as "Skipped"; pytest itself says 0 (tests that skipped) or 5 (a module that skipped at
    import, nothing collected) and ctest would count a pass or a failure. One test that ran is a run."""
    status = session.config.getoption("all_skipped_status")
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    if status is None or reporter is None or exitstatus not in (0, 5):
        return
    if reporter.stats.get("skipped") and not any(reporter.stats.get(outcome) for outcome in RAN):
        session.exitstatus = status

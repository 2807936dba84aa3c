# The suite's fixtures for every test directory (pytest loads this file as the rootdir's conftest).
pytest_plugins = ["sgtesting.fixtures"]

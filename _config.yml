title: Energy efficiency of resonant haptic actuators
author: lra_lib developers
only_build_toc_files: true
exclude_patterns: [".venv", "_build", "README.md", "tests", ".pytest_cache", ".hypothesis", "*.egg-info", "lra_lib"]
execute:
  execute_notebooks: force
  timeout: 300
  allow_errors: false
sphinx:
  config:
    nitpicky: true
    nb_execution_raise_on_error: true

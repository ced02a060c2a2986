title: Energy efficiency of resonant haptic actuators
author: lra_lib developers
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [".venv", "_build", "README.md", "tests", ".pytest_cache", ".hypothesis", "explorer",
                   "*.egg-info", "lra_lib", ".ci"]

execute:
  execute_notebooks: force
  timeout: 300
  allow_errors: false

parse:
  myst_enable_extensions:
    - amsmath
    - dollarmath
    - colon_fence
    - deflist

bibtex_bibfiles:
  - book/references.bib

html:
  favicon: book/favicon.svg
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  home_page_in_navbar: true

# The PDF is printed from the HTML (make pdf), not through LaTeX.
latex:
  use_jupyterbook_latex: false

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  thebe: false

sphinx:
  local_extensions:
    dedupe_assets: book/_ext
    stamp: book/_ext
    authoryear: book/_ext
    parallel_reads: book/_ext
    print_style: book/_ext
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
  config:
    nitpicky: true
    # the API reference's type names (ndarray, LinearSystem, ...) are not
    # cross-referenced: without the network there is no intersphinx
    nitpick_ignore_regex: [["py:class", ".*"], ["py:obj", ".*"], ["py:data", ".*"], ["py:func", ".*"], ["py:mod", ".*"], ["py:meth", ".*"], ["py:attr", ".*"], ["py:exc", ".*"]]
    autodoc_member_order: bysource
    autodoc_typehints: none
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    nb_execution_raise_on_error: true
    nb_execution_show_tb: true
    nb_render_markdown_format: myst
    numfig: true
    math_numfig: true
    math_eqref_format: "({number})"
    bibtex_reference_style: author_year
    bibtex_default_style: authoryear
    html_show_copyright: false
    html_context:
      default_mode: light
    suppress_warnings: ["mystnb.unknown_mime_type"]
    # MathJax is served from the build folder (installed from the npm
    # registry by `make book`), so equations render with no network.
    html_static_path: [".venv/mathjax/node_modules"]
    mathjax_path: "mathjax/es5/tex-mml-chtml.js"

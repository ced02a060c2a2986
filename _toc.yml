format: jb-book
root: book/intro
chapters:
  - file: notebooks/q1_model
  - file: notebooks/q2_energy_flows
  - file: notebooks/q3_leakage
  - file: notebooks/q4_experiments
  - file: notebooks/battery_view
  - file: notebooks/real_lra
  - file: notebooks/driver
  - file: notebooks/hands
  - file: notebooks/design_space
  - file: book/explorer
  - file: notebooks/conclusions
  - file: notebooks/errata
  - file: book/symbols
  - file: book/api
  - file: book/references

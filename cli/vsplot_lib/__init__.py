"""vsplot: figures of the paper's kinds (Gans, Hutchinson & Corke, IJRR 2003, section 4) and a
one-page README.md for a vsbench results folder.

It reads only the results contract of docs/ARCHITECTURE.md ("Results"): episodes.csv, summary.csv,
trajectories/*.csv and manifest.json. Modules:

- contract: loading and validating a results folder (ContractError -> exit code 2)
- style:    metric and task labels, units, the fixed colours per controller and depth mode
- grids:    aggregation per grid cell and which figure kinds a run's grid calls for
- figures:  builders returning matplotlib Figures (tests count their panels)
- summary:  the results/<name>/README.md writer
- main:     the command line
"""

__version__ = "0.1.0"

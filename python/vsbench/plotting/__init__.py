"""The figures of a results folder, shared by vsplot (cli/vsplot) and vsbench.Results.plot.

- contract: loading and validating a results folder (ContractError -> vsplot's exit code 2)
- style:    metric and task labels, units, the colours per controller and depth mode
- grids:    aggregation per grid cell and which figure kinds a run's grid calls for
- figures:  one builder per figure kind, each returning a matplotlib Figure
- animate:  one recorded episode as an animation
- api:      vsbench.Results.plot / animate (the figures by name, controllers chosen and ordered)

Imported on first use only: matplotlib is needed for figures, not to run or load results.
"""

"""Parameter sweeps and Monte Carlo studies of scenarios, run on Dask distributed (`tether sweep`).

One concept per module: :mod:`.spec` (the sweep file), :mod:`.paths` (dotted paths into a scenario),
:mod:`.cases` (the cases a sweep expands to), :mod:`.metrics` (named extractors on a finished run),
:mod:`.task` (one case, run on a worker), :mod:`.cluster` (the Dask client), :mod:`.api` (a whole sweep),
:mod:`.results` (the Parquet table and summary.md), :mod:`.plots` (figures by the sweep's shape),
:mod:`.progress` (the terminal line). Dask, pandas and matplotlib are imported where they are used, so
that `tether --help` stays light.
"""

"""Campaigns: many runs of one spec — over seeds, scenarios and overridden values — on the
local cores or a Ray cluster, with their reports, tables and plots (`redcube sweep`).

plan      what to run: the variants of the spec, the scenarios, the seeds, the jobs
job       running one job, the same wherever it runs
backends  where jobs run: local worker processes, or Ray tasks
sweep     running a plan into its folder, resumably
summary   the CSV and the Markdown tables; plots: the figures
"""

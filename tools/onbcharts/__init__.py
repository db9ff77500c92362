"""Chart modules for tools/charts.py: each module has render(results_dir, out_dir) -> list[str]."""

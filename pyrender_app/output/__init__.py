"""What the commands write and show: PNGs and pictures, heat maps and grids, plots, HTML pages."""

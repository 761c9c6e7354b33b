"""Measurements of rendered images: metrics, compare, bench, the hard cases and the stress sweep."""

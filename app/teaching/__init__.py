"""Explaining a pixel: probe, equation text, term views, curves, code view."""

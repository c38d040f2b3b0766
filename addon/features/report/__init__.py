"""Findings about a .blend file (the batch tool's report); no UI."""

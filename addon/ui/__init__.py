"""Shared UI helpers for the feature packages (poll messages, the sidebar tab, app handlers).
They take Blender's UI objects and never import a feature."""

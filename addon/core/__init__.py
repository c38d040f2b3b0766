"""The add-on's logic on plain data: numpy arrays and rotkit, never bpy or mathutils (a test checks)."""

"""One package per feature: its operators, panel and properties. A feature imports core/, blender/
and ui/, never another feature (a test checks)."""

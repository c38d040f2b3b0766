"""The Blender boundary: the only code that reads Blender data into arrays or writes arrays back
(meshes, keys, channels, poses, transforms, the action API, scenes, the selection)."""

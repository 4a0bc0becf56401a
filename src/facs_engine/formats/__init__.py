"""File formats as free functions, one module per format (as trimesh's ``exchange``).

Writers take arrays and return bytes or write one file atomically; readers return plain data.
Back ends and the CLI only orchestrate. Nothing here imports OpenGL.
"""

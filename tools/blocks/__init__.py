"""The renderers of tools/docs.py: one module per kind of generated block, each ``render(data) -> str``."""

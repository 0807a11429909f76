"""Files fjdsc reads and writes, safely.

- ``folder``: output folders that cannot lose a user's data (marker, lock, atomic swap);
- ``paths``: the names and paths a folder may be written at, checked before any work;
- ``yaml_file``: YAML read with ``safe_load``, bounded against hostile files.
"""

"""The MJCF models shipped with zonetraj, installed as the package data ``zonetraj.models``
(``zonetraj.model.builtin`` finds them by name)."""

"""The ``auvtrack`` command: parser and dispatch, ``check``/``list``/``show``, ``run`` and its redraws."""

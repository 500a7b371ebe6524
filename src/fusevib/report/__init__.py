"""Reports: figures, metrics and the ``fusevib reproduce`` run."""

"""Built-in back ends of facs-engine, registered through the ``facs_engine`` entry-point group."""

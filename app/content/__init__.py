"""Made content: parameter sweeps and animations."""

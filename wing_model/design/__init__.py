"""Design tools: parametric performance charts and mission optimisation."""

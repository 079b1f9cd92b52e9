"""numpy references of the nodes' estimators: the algebra each C estimator is checked against on shared
vectors, and the offline estimators of ``orac evaluate`` (production code; tests import them from here)."""

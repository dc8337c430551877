"""The classifier-system engine, one module per mechanism of the paper.

``rules`` (ternary conditions, σ, matching, the message encoder), ``store`` (the
classifier store and its view for viewers), ``approaches`` (the five matching-pool
approaches), ``auction``, ``taxes``, ``clearinghouse``, ``ga``, ``covering`` (ours, off
by default), ``performance`` (eq. (1)), ``cycle`` (the execution cycle, one function
and one record per step), ``trace`` (the record of a whole cycle), ``state`` (save and
load), ``classifier_system`` (the steps in order over one system's state) and
``batch`` (many seeds through the same steps)."""

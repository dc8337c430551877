"""The classifier-system engine: rules, store, approaches, auction, taxes,
clearinghouse, GA, performance and the execution cycle."""

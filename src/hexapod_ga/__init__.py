"""Evolving hexapod gaits: decentralized GA, cooperative coevolution and a centralized GA."""

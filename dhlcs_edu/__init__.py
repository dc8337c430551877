"""dhlcs-edu: a Holland-style learning classifier system and the five
default-hierarchy approaches of Baneamoon & Abdul Salam.

Layers, each importing only those before it: ``engine`` < ``environments`` <
``experiments`` < ``teaching``; ``cli`` (the ``dhlcs`` command) on top of them all.
"""

__version__ = "0.1.0"

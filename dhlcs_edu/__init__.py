"""dhlcs-edu: a Holland-style learning classifier system and the five
default-hierarchy approaches of Baneamoon & Abdul Salam."""

__version__ = "0.1.0"

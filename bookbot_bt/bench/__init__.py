"""Benchmarks run by `bookbot bench NAME`; each module: ``add_arguments``, ``run``.

Module level imports stay in the standard library; heavy imports go inside ``run``.
"""

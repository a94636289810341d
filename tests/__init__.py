"""Tests, one package per folder: modules are named by their path (``tests.physics.test_cli``,
``tests.explorer.test_links``), so equal file names in ``tests/physics``, ``tests/explorer`` and
``tests/explorer/browser`` coexist and a test module can import a helper from another."""

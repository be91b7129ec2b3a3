"""Diagrams and the formal description, generated from the checked intermediate form only.

- `graph`: the neutral diagram graph (nodes, edges, clusters) and its builder;
- `views`, `dfd`: the structure, FSM and data-flow views, from an `ir.System`;
- `dot`, `mermaid`: the graph as DOT or Mermaid text;
- `diagrams`: which diagrams a system has, their file names, writing and Graphviz rendering;
- `document`, `describe`, `formulas`, `tables`, `instances`: the formal description as a
  neutral document;
- `markdown`, `latex`: the document as Markdown with math, or as a LaTeX document;
- `docs`: writing a description with its figures beside it.

Import from the modules (`redcube.export.diagrams`, `redcube.export.docs`); the package
re-exports nothing, so that its module names stay the modules.
"""

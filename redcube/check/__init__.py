"""`redcube check`: safety properties of the whole system, decided by the SMT solver.

`props` reads properties, `model` turns a System into a transition system, `engine` decides
(bounded model checking, k-induction) and `scenario` turns a counterexample into a scenario
for the scripted plant and replays it.
"""

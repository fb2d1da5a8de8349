"""`hilbench qualify`: how many deliberately faulty control systems does a test program catch?"""

from hilbench.qualify.mutants import MUTANTS, Mutant, mutant_by_id
from hilbench.qualify.run import qualify_main

__all__ = ["MUTANTS", "Mutant", "mutant_by_id", "qualify_main"]

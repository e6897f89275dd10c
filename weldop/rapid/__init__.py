"""RAPID language support shared by the post-processor, `weldop diff` and the tests:
identifier rules and a parser of program modules."""

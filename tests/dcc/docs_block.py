"""Runs a Python block of the docs inside Blender, as the DCC checks do: the block after the
marker `<!-- tests/dcc/<script> runs the next block`, its first line (the user's settings)
replaced by the test's own."""


def runDocsBlock(docsPath, script, firstLine, check):
    """Executes the block marked for @a script in @a docsPath with @a firstLine (which must
    assign the same names as the block's own first line) in place of its first line."""
    with open(docsPath) as f:
        docs = f.read()
    marker = f"<!-- tests/dcc/{script} runs the next block"
    check(marker in docs, f"{docsPath}: no block marked for this test")
    block = docs[docs.index(marker):]
    block = block[block.index("```python\n") + len("```python\n"):]
    block = block[:block.index("```")]
    first, rest = block.split("\n", 1)
    names = firstLine.split("=")[0]
    check(first.startswith(names + "= "), f"the docs' script starts with {first!r}")
    exec(firstLine + "\n" + rest, {"__name__": "docs_script"})

"""lolnmpc codegen: declares the NMPC models symbolically with CasADi and emits
the versioned IR (``generated/<model>.ir.json``) and CasADi golden values
(``generated/<model>.golden.json``) that ``build.rs`` renders into Rust.

Regenerate everything with ``python -m lolnmpc_codegen``.
"""

__version__ = "0.1.0"

"""The book's own code: what only the book of :mod:`decoupling` needs.

The library, :mod:`decoupling`, never imports this package. It holds

report          side-by-side comparison of the report's printed numbers
                with the recomputed ones, and Markdown tables
reported        the numbers the report prints, typed once
analytic_report the report's own formulas and tables of section 2, beside
                :mod:`decoupling.analytic`
badinput        the catalogue of bad calls behind the page "Bad input and
                the answers it gets"
placement       the actuator-placement chapter's figures and explorer
"""
__all__ = ["report", "reported", "analytic_report", "badinput", "placement"]

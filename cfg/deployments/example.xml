<?xml version="1.0"?>
<!-- The framework example: Ticker publishes five ticks, Printer prints them and ends the run. -->
<deployment name="example">
  <component name="Ticker" library="example_ticker" cfg="examples/Ticker.xml"/>
  <component name="Printer" library="example_printer" cfg="examples/Printer.xml"/>
</deployment>

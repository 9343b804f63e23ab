<?xml version="1.0" encoding="Shift_JIS"?>
<busca-scenario seed="1" name="�"/>

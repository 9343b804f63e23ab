<busca-scenario name="bad">
  <sumo car_follow="IDM"/>
</busca-scenario>

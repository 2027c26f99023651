<robot name="empty">
  <material name="grey"/>
</robot>

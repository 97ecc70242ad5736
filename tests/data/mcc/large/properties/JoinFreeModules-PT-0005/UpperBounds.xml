<?xml version="1.0"?>
<property-set xmlns="http://mcc.lip6.fr/">
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-00</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p2</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-01</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p18</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-02</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p4</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-03</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p14</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-04</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p6</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-05</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p15</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-06</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p2</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-07</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p6</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-08</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p18</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-09</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p16</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-10</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p7</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-11</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p17</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-12</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p18</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-13</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-14</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p19</place>
      </place-bound>
    </formula>
  </property>
  <property>
    <id>JoinFreeModules-PT-0005-UpperBounds-15</id>
    <description>Automatically generated</description>
    <formula>
      <place-bound>
        <place>p1</place>
      </place-bound>
    </formula>
  </property>
</property-set>
